"""MillApp: the operator console; F1 E-stop and F2 machine on/off work on every screen."""

from __future__ import annotations

import os
from typing import Callable, Iterable

from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from console.engine.api import TaskState
from console.ui.loader import default_verifier
from console.ui.screens.main import MainScreen


class MillApp(App):
    """Owns the engine link; the main screen does the work."""

    TITLE = "mill-console"
    CSS_PATH = "styles/app.tcss"
    HORIZONTAL_BREAKPOINTS = [(0, "-narrow"), (120, "-wide")]
    VERTICAL_BREAKPOINTS = [(0, "-short"), (36, "-tall")]
    BINDINGS = [
        Binding("f1", "estop_toggle", "E-stop", priority=True, id="estop"),
        Binding("f2", "machine_toggle", "On/Off", priority=True, id="machine"),
        Binding("ctrl+q", "quit", "Quit", show=False, priority=True, id="quit"),
    ]

    def __init__(self, link, profile, *, verifier: Callable | None = None, dialect: str | None = None,
                 program: str | None = None, poll: bool = True, start_dir: str | None = None,
                 verify_in_process: bool = True):
        super().__init__()
        self.verify_in_process = verify_in_process  # tests with an in-memory fake verifier pass False
        self.link = link
        self.profile = profile
        self.verifier = verifier or default_verifier
        self.dialect = dialect
        self.start_dir = start_dir or os.getcwd()
        self.main = MainScreen(link, profile, verifier=self.verifier, dialect=dialect,
                               program_path=program, poll=poll)

    def on_mount(self) -> None:
        self.link.start()
        self.push_screen(self.main)

    def on_unmount(self) -> None:
        self.link.close()

    def action_estop_toggle(self) -> None:
        status = self.link.snapshot.status
        if status.state == TaskState.ESTOP:
            self.link.send("estop_reset")
            self.main.say("E-stop reset requested")
        else:
            self.link.send("estop")
            self.main.say("E-STOP", "error")

    def action_machine_toggle(self) -> None:
        state = self.link.snapshot.status.state
        if state == TaskState.ESTOP:
            self.main.say("machine on refused: E-stop is active (F1 resets)", "warning")
        elif state == TaskState.FAULT:
            self.main.say("machine on refused: a fault is latched (F3 resets)", "warning")
        elif state == TaskState.OFF:
            self.link.send("machine_on")
        else:
            self.link.send("machine_off")

    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        yield from super().get_system_commands(screen)
        seen = set()
        for binding in list(self.BINDINGS) + list(MainScreen.BINDINGS):
            action = binding.action.split("(")[0]
            if binding.description in seen:
                continue
            seen.add(binding.description)
            target = self if binding in self.BINDINGS else self.main
            reason = self.main.refusal_for(action)
            help_text = f"key {binding.key}" + (f" - disabled: {reason}" if reason else "")
            yield SystemCommand(binding.description, help_text, self._runner(target, binding.action, reason))

    def _runner(self, target, action: str, reason: str | None):
        async def run() -> None:
            if reason:
                self.main.say(f"refused: {reason}", "warning")
                return
            await self.run_action(action, target)
        return run

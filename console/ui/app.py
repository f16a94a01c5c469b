"""MillApp: the operator console; F1 E-stop and F2 machine on/off work on every screen."""

from __future__ import annotations

import os
from typing import Callable, Iterable

from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from console.engine.api import TaskState
from console.ui.key_names import printed_key
from console.ui.loader import default_verifier
from console.ui.screens.confirm import ConfirmScreen
from console.ui.screens.main import MainScreen

MOVING = (TaskState.AUTO, TaskState.MDI, TaskState.HOMING, TaskState.JOG)


class MillApp(App):
    """Owns the engine link; the main screen does the work."""

    TITLE = "mill-console"
    CSS_PATH = "styles/app.tcss"
    HORIZONTAL_BREAKPOINTS = [(0, "-narrow"), (120, "-wide")]
    VERTICAL_BREAKPOINTS = [(0, "-short"), (36, "-tall")]
    BINDINGS = [
        Binding("f1", "estop_toggle", "E-stop", priority=True, id="estop"),
        Binding("f2", "machine_toggle", "On/Off", priority=True, id="machine"),
        Binding("ctrl+q", "request_quit", "Quit", show=False, priority=True, id="quit"),
        Binding("f12", "remote_toggle", "Remote operation arm/disarm", show=False, priority=True, id="remote"),
    ]

    def __init__(self, link, profile, *, verifier: Callable | None = None, dialect: str | None = None,
                 program: str | None = None, poll: bool = True, start_dir: str | None = None,
                 verify_in_process: bool = True, persist: bool = True, predict: bool = True, remote=None):
        super().__init__()
        self.remote = remote                # RemoteGate when an OPC UA server is attached (--opcua)
        self._remote_thread = None
        self.verify_in_process = verify_in_process  # tests with an in-memory fake verifier pass False
        self.link = link
        self.profile = profile
        self.verifier = verifier or default_verifier
        self.dialect = dialect
        self.start_dir = start_dir or os.getcwd()
        self.main = MainScreen(link, profile, verifier=self.verifier, dialect=dialect,
                               program_path=program, poll=poll, persist=persist, predict=predict)

    def on_mount(self) -> None:
        self.link.start()
        self.push_screen(self.main)
        if self.remote is not None:
            from console.shopfloor.remote import GateThread
            self.remote.notify = lambda notice: self.call_from_thread(self._remote_notice, notice)
            self._remote_thread = GateThread(self.remote)
            self._remote_thread.start()

    def on_unmount(self) -> None:
        if self._remote_thread is not None:
            self._remote_thread.stop()
        self.main.stop_prediction()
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

    def action_remote_toggle(self) -> None:
        """F12: the operator's consent to remote operation over OPC UA (E-stop release is never remote)."""
        if self.remote is None:
            self.main.say("remote operation: no OPC UA server (start the console with --opcua HOST:PORT)",
                          "warning")
            return
        self.remote.arm(not self.remote.armed)
        self.main.say("remote operation ARMED: listed OPC UA users may load, start, hold, resume and reset"
                      if self.remote.armed else "remote operation disarmed: remote requests are refused",
                      "warning" if self.remote.armed else "information")

    def _remote_notice(self, notice) -> None:
        severity = "information" if notice.ok else "warning"
        self.main.say(f"remote {notice.action} by {notice.user}: {notice.text}", severity)

    def action_request_quit(self) -> None:
        """Ctrl-Q: at once when nothing moves; asks first while a program, MDI, homing or jog runs."""
        if isinstance(self.screen, ConfirmScreen):
            return
        state = self.link.snapshot.status.state
        if state not in MOVING:
            self.exit()
            return
        def answered(yes: bool | None) -> None:
            if yes:
                self.link.send("abort")
                self.exit()
            else:
                self.main.say("quit cancelled: the machine keeps going")
        self.push_screen(ConfirmScreen(f"The machine is busy ({state.value.lower()}). Quit? "
                                       "Quitting stops it (abort)."), answered)

    def all_bindings(self) -> list[Binding]:
        palette = Binding("ctrl+p", "command_palette", "Command palette", show=False)
        return list(self.BINDINGS) + list(MainScreen.BINDINGS) + [palette]

    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        for command in super().get_system_commands(screen):
            if command.title != "Quit":      # ours asks first while the machine moves
                yield command
        seen = set()
        for binding in list(self.BINDINGS) + list(MainScreen.BINDINGS):
            action = binding.action.split("(")[0]
            if binding.description in seen:
                continue
            seen.add(binding.description)
            target = self if binding in self.BINDINGS else self.main
            reason = self.main.refusal_for(action)
            keys = printed_key(binding.key)
            help_text = f"key {keys}" + (f" - disabled: {reason}" if reason else "")
            yield SystemCommand(binding.description, help_text, self._runner(target, binding.action, reason))

    def _runner(self, target, action: str, reason: str | None):
        async def run() -> None:
            if reason:
                self.main.say(f"refused: {reason}", "warning")
                return
            await self.run_action(action, target)
        return run

    def on_calibrate_screen_profile_saved(self, message) -> None:
        self.main.say(f"calibration saved to {message.path}; restart the console to run with it")


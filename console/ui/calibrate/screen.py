"""CalibrateScreen: pick a wizard, then each step shows what will move and runs only on Enter; Esc cancels."""

from __future__ import annotations

import textwrap
from pathlib import Path

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.message import Message
from textual.screen import Screen
from textual.widgets import DataTable, Footer, Label, OptionList, Static
from textual.widgets.option_list import Option

from console.calibration.catalog import WIZARDS, make_wizard
from console.calibration.driver import Driver
from console.ui.calibrate.results import plots, rows

MIN_VALUE_COLUMNS = 12
CELL_PADDING_COLUMNS = 4      # a DataTable cell pads one column each side

TICK_S = 1.0 / 30.0
AXIS_CHOICES = ("all", "x", "y", "z")
SINGLE_AXIS = ("backlash", "pitch")


class CalibrateScreen(Screen):
    """The wizards of console/calibration with a step-by-step guide; the profile changes only on Save."""

    class ProfileSaved(Message):
        """Posted to the app after a wizard saved the profile: reload it from `path`."""

        def __init__(self, path: Path, updates: dict) -> None:
            super().__init__()
            self.path = path
            self.updates = updates

    CSS_PATH = "calibrate.tcss"
    # Engine time one UI tick may run on a virtual clock (None: only the wall-time budget bounds it).
    # Tests set it so a step's progress per tick does not depend on how fast the machine is.
    engine_budget_s: float | None = None
    BINDINGS = [
        Binding("enter", "confirm", "Start / next step", priority=True, id="cal-confirm"),
        Binding("escape", "cancel", "Cancel / back", priority=True, id="cal-cancel"),
        Binding("m", "mark", "Needle moved", id="cal-mark"),
        Binding("n", "decline", "No: do not save", id="cal-decline"),
        Binding("a", "toggle_auto", "Sensor / dial gauge", id="cal-auto"),
        Binding("x", "axis('x')", "X", show=False),
        Binding("y", "axis('y')", "Y", show=False),
        Binding("z", "axis('z')", "Z", show=False),
        Binding("0", "axis('all')", "All axes", show=False),
    ]

    def __init__(self, client, profile, *, name: str | None = None, wizard_options: dict | None = None):
        super().__init__(name=name)
        self.wizard_options = dict(wizard_options or {})     # e.g. {"repeats": 2} (tests, quick runs)
        self.client = client
        self.profile = profile
        self.profile_path = Path(profile.path)
        self.axis = "all"
        self.auto = True
        self.wizard = None
        self.driver: Driver | None = None
        self.outcome = ""           # "saved", "cancelled", "failed: ...", "done"
        self.measured_drive: dict = {}   # {axis: (Km, tau_m)} from a finished tau run, for pid

    # --- layout ---
    def compose(self) -> ComposeResult:
        with Vertical(id="calibrate"):
            yield Label(f"Calibrate: {self.profile.name}  ({self.profile_path})", id="cal-title")
            with Horizontal(id="cal-body"):
                with Vertical(id="cal-left"):
                    yield OptionList(*[Option(f"{k}: {v}", id=k) for k, v in WIZARDS.items()], id="cal-list")
                    yield Label("", id="cal-options")
                with VerticalScroll(id="cal-right"):
                    yield Label("Choose a wizard and press Enter.", id="cal-step")
                    yield Label("", id="cal-moves")
                    yield Label("", id="cal-live")
                    yield DataTable(id="cal-results", show_cursor=False)
                    yield Static("", id="cal-plot")
                    yield Static("", id="cal-log")
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#cal-results", DataTable).add_columns("result", "value")
        self._show_options()
        self.set_interval(TICK_S, self._tick)

    def on_unmount(self) -> None:
        """Leaving with a wizard still going (the app popped us): stop it and put the settings back."""
        w = self.wizard
        if w is None or w.state not in ("waiting", "running", "cancelling"):
            return
        w.cancel()
        waited, pumps = 0.0, 0
        while w.state == "cancelling" and waited < 5.0 and pumps < 10_000:   # the axes stop in a second or two
            pumps += 1
            wait = w.pump() or 0.0
            if wait:
                self.client.sleep(wait)
                waited += wait

    # --- actions ---
    def action_confirm(self) -> None:
        w = self.wizard
        if w is None:
            option = self.query_one("#cal-list", OptionList)
            if option.highlighted is None:
                option.highlighted = 0
            self._start(option.get_option_at_index(option.highlighted).id)
        elif w.state == "waiting":
            w.confirm()
            self._show_step()
        elif w.state in ("done", "cancelled", "failed"):
            self._close_wizard()

    def action_cancel(self) -> None:
        w = self.wizard
        if w is None:
            self.app.pop_screen()
            return
        if w.state in ("waiting", "running"):
            w.cancel()
            self.outcome = "cancelled"
            self._show_step()
        elif w.state != "cancelling":
            self._close_wizard()

    def action_decline(self) -> None:
        """Commissioning: "no" to a proposal; the engine goes back to the profile's values and the next stage comes."""
        w = self.wizard
        if w is not None and w.state == "waiting" and w.step is not None and w.step.skip is not None:
            w.decline()
            self._show_step()
            self._show_results()

    def action_mark(self) -> None:
        if self.wizard is not None and hasattr(self.wizard, "mark"):
            self.wizard.mark()

    def action_toggle_auto(self) -> None:
        if self.wizard is None:
            self.auto = not self.auto
            self._show_options()

    def action_axis(self, axis: str) -> None:
        if self.wizard is None and axis in AXIS_CHOICES:
            self.axis = axis
            self._show_options()

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        if self.wizard is None:
            self._start(event.option.id)

    # --- wizard lifecycle ---
    def _start(self, name: str) -> None:
        axis = None if self.axis == "all" else self.axis
        if name in SINGLE_AXIS and axis is None:
            axis = "x"
        options = dict(self.wizard_options)
        if name == "pid" and self.measured_drive:
            options["drive"] = self.measured_drive
        try:
            self.wizard = make_wizard(name, self.client, self.profile, axis=axis, save=True, auto=self.auto,
                                      profile_path=self.profile_path, **options)
        except (ValueError, KeyError) as exc:
            self.query_one("#cal-step", Label).update(f"cannot start {name}: {exc}")
            return
        self.driver = Driver(self.wizard, paced=lambda: getattr(self.wizard, "watching", False))
        self.outcome = ""
        self.query_one("#cal-list", OptionList).disabled = True
        self._clear_results()                   # nothing of the previous wizard stays on this one's page
        self._show_step()

    def _close_wizard(self) -> None:
        self.wizard = None
        self.driver = None
        self.query_one("#cal-list", OptionList).disabled = False
        self.query_one("#cal-list", OptionList).focus()
        self.query_one("#cal-step", Label).update(f"{self.outcome or 'closed'}. Choose a wizard and press Enter.")
        for wid in ("#cal-moves", "#cal-live"):
            self.query_one(wid, Label).update("")

    def _tick(self) -> None:
        w = self.wizard
        if w is None or self.driver is None:
            return
        before = (w.state, w.index)
        if w.state in ("running", "cancelling"):
            self.driver.tick(engine_budget_s=self.engine_budget_s)
            gauge = getattr(w, "gauge", None)
            live = f"{self._progress(w) or 'running'}   (engine time {self.client.status().time_s:.1f} s)"
            if gauge is not None and w.name == "backlash" and w.index == 0:
                live += f"   dial gauge {gauge:+.4f} {self.profile.unit_name}"
            self.query_one("#cal-live", Label).update(live)
        if (w.state, w.index) != before:
            if w.state != "running":
                self.query_one("#cal-live", Label).update("")
            if w.name == "tau" and getattr(w, "fits", None):
                self.measured_drive.update({a: (f.km_rad_per_s_per_v, f.tau_s) for a, f in w.fits.items()})
                self._show_options()
            if w.state == "done":
                self.outcome = "saved" if w.saved_path else "done"
                if w.saved_path:
                    self.app.post_message(self.ProfileSaved(w.saved_path, w.updates()))
            elif w.state == "failed":
                self.outcome = f"failed: {w.error}"
            elif w.state == "cancelled":
                self.outcome = "cancelled"
            self._show_step()
            self._show_results()

    # --- display ---
    @staticmethod
    def _progress(w) -> str:
        """What the running step is doing; pid's drive steps report through its tau wizard."""
        inner = getattr(w, "tau", None)
        return w.progress or (inner.progress if inner is not None else "")

    def _clear_results(self) -> None:
        self.query_one("#cal-results", DataTable).clear()
        for wid in ("#cal-plot", "#cal-log"):
            self.query_one(wid, Static).update("")
        self.query_one("#cal-live", Label).update("")

    def _show_options(self) -> None:
        sensor = "table-side sensor (auto)" if self.auto else "dial gauge: you press M"
        model = "measured (tau run)" if self.measured_drive else "the profile's (run tau first to measure)"
        self.query_one("#cal-options", Label).update(
            f"axis: {self.axis.upper()} (keys X Y Z, 0 = all)\nbacklash: {sensor} (key A)\npid model: {model}")

    def _show_step(self) -> None:
        w = self.wizard
        step_label = self.query_one("#cal-step", Label)
        moves = self.query_one("#cal-moves", Label)
        if w.state == "cancelling":
            step_label.update("Cancelling: stopping the axes, then putting the engine's settings back...")
            moves.update("")
            return
        if w.state in ("cancelled", "failed", "done"):
            text = {"cancelled": "Cancelled: the profile is unchanged.",
                    "failed": f"Failed: {w.error}. The profile is unchanged.",
                    "done": f"Done. Saved to {w.saved_path} (previous kept as .bak)." if w.saved_path else "Done."}
            step_label.update(text[w.state] + "  Enter or Esc: back to the list")
            moves.update("")
            return
        step = w.step
        step_label.update(f"{w.name}: step {w.index + 1} of {len(w.steps)}: {step.title}")
        if step.skip is not None:
            what = (f"Nothing moves. Enter saves the values in the table (before -> after) to "
                    f"{_save_target(w.current.path)} (previous kept as .bak); N: no, do not save.")
            self._show_proposal(w.proposal())
        elif step.title.startswith("Save"):
            values = ", ".join(f"{k} = {v if not isinstance(v, list) else f'{len(v)} rows'}"
                               for k, v in w.updates().items())
            what = f"Nothing moves. Writes {values} to {_save_target(w.profile_path)} (previous kept as .bak)."
        else:
            what = f"Will move: {step.moves}" if step.moves else "Nothing moves."
        hint = "Enter: go   Esc: cancel" if w.state == "waiting" else "running   Esc: stop and cancel"
        if w.name == "backlash" and not w.auto and w.index == 0 and w.state == "running":
            hint += "   M: the needle moved"
        moves.update(f"{what}\n{hint}")

    def _show_proposal(self, changes) -> None:
        pairs = [(key, f"{_short(before)} -> {_short(after)}") for key, before, after in changes]
        self._fill_results(pairs or [("(no change proposed)", "")])

    def _fill_results(self, pairs: list[tuple[str, str]]) -> None:
        """Name and value side by side; a long value wraps onto more lines instead of leaving the screen."""
        table = self.query_one("#cal-results", DataTable)
        table.clear()
        room = self.query_one("#cal-right").scrollable_content_region.width
        name_columns = max((len(name) for name, _ in pairs), default=0)
        value_columns = max(MIN_VALUE_COLUMNS, room - name_columns - CELL_PADDING_COLUMNS)
        for name, value in pairs:
            lines = textwrap.wrap(value, value_columns) or [""]
            table.add_row(name, "\n".join(lines), height=len(lines))

    def _show_results(self) -> None:
        w = self.wizard
        if w.state == "waiting" and w.step is not None and w.step.skip is not None:
            self._show_proposal(w.proposal())
            self.query_one("#cal-log", Static).update("\n".join(w.log[-12:]))
            return
        extra = w.details() if hasattr(w, "details") else {}
        unit = self.profile.unit_name
        pairs: dict[str, str] = {}
        for key, value in rows(w.result(), unit) + rows(extra, unit):
            pairs.setdefault(key, value)        # details repeat none of the result's rows
        self._fill_results(list(pairs.items()))
        self.query_one("#cal-plot", Static).update("\n".join(plots(w)))
        self.query_one("#cal-log", Static).update("\n".join(w.log[-12:]))


def _short(value) -> str:
    if value is None:
        return "(none)"
    if isinstance(value, list):
        return f"{len(value)} rows"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _save_target(path) -> str:
    """Where a save goes: a shipped template is never written, the user's own copy is (profile/save.py)."""
    from console.profile.loader import is_shipped_template
    from console.profile.user_dir import user_profile_path
    path = Path(path)
    return f"your copy {user_profile_path(path.stem)}" if is_shipped_template(path) else str(path)

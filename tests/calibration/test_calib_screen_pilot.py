"""Pilot: the backlash wizard walked to a saved profile, and cancelled halfway leaving the file byte-identical."""

import shutil
from pathlib import Path

import pytest
from calib_helpers import NEAR_HOME
from textual.app import App

from console.engine import connect
from console.profile import PROFILE_DIR, load_profile, save_profile_values
from console.ui.calibrate import CalibrateScreen
from console.ui.calibrate import screen as screen_module


class PacedScreen(CalibrateScreen):
    CSS_PATH = str(Path(screen_module.__file__).with_name("calibrate.tcss"))   # relative paths follow the subclass
    engine_budget_s = 0.5        # engine seconds per 1/30 s tick: a step lasts long enough to be caught mid-way


class CrawlScreen(PacedScreen):
    engine_budget_s = 0.05       # the ~30 s measuring step takes ~600 ticks: still running when the test acts


class Host(App):
    def __init__(self, client, profile, screen=CalibrateScreen):
        super().__init__()
        self.client, self.profile, self.screen_class = client, profile, screen

    def on_mount(self) -> None:
        self.push_screen(self.screen_class(self.client, self.profile, wizard_options={"repeats": 2}))


@pytest.fixture
def setup(tmp_path):
    path = tmp_path / "mill.toml"
    shutil.copy(PROFILE_DIR / "lc30a.toml", path)
    save_profile_values(path, {"axes.z.backlash": 0.003, **NEAR_HOME})   # a wrong backlash the wizard must fix
    (tmp_path / "mill.toml.bak").unlink()
    profile = load_profile(path)
    client = connect(profile, "sim", virtual=True)
    yield path, profile, client
    client.close()


async def _until(pilot, predicate, polls=6000):       # up to ~60 s on a loaded machine
    for _ in range(polls):
        if predicate():
            return
        await pilot.pause(0.01)
    raise AssertionError("timed out waiting for the wizard")


async def _measure_z_backlash(pilot, screen):
    """Backlash on Z, its measuring step confirmed and run to the wait before step 2: the wizard."""
    await pilot.press("z", "enter", "enter")
    w = screen.wizard
    await _until(pilot, lambda: w.state == "waiting" and w.index == 1)
    return w


async def test_backlash_wizard_walks_to_a_saved_profile(setup):
    path, profile, client = setup
    original = path.read_bytes()
    app = Host(client, profile)
    async with app.run_test() as pilot:
        screen = app.screen
        await pilot.press("z", "enter")                 # wizard 1 (backlash) on Z
        w = screen.wizard
        assert w.name == "backlash" and w.axis == "z" and w.state == "waiting"
        assert "Z moves" in str(screen.query_one("#cal-moves").render())
        await pilot.press("enter")                      # confirm: measure
        await _until(pilot, lambda: w.state == "waiting" and w.index == 1)
        assert path.read_bytes() == original            # nothing saved yet
        await pilot.press("enter")                      # confirm: check with compensation
        await _until(pilot, lambda: w.state == "waiting" and w.index == 2)
        assert "Nothing moves" in str(screen.query_one("#cal-moves").render())
        await pilot.press("enter")                      # confirm: save
        await _until(pilot, lambda: w.state == "done")
        assert screen.outcome == "saved"
    saved = load_profile(path)
    assert saved.axes["z"].backlash == pytest.approx(profile.sim.axes["z"].backlash, abs=1e-9)
    assert path.with_name("mill.toml.bak").read_bytes() == original
    assert w.result()["residual"] <= 1e-4


async def test_cancel_halfway_leaves_the_profile_byte_identical(setup):
    path, profile, client = setup
    original = path.read_bytes()
    app = Host(client, profile, PacedScreen)
    async with app.run_test() as pilot:
        screen = app.screen
        await pilot.press("z", "enter", "enter")        # start the wizard, confirm the measuring step
        w = screen.wizard
        await _until(pilot, lambda: w.state == "waiting" and w.index == 1)
        assert len(w.samples) == 2
        t0 = client.status().time_s
        await pilot.press("enter")                      # the check step: homes, then runs a program
        await _until(pilot, lambda: client.status().time_s > t0 + 2.0)
        # halfway: homing or the program after it (Pilot's press waits for idle, so how far is not fixed)
        assert w.state == "running" and client.status().state in ("HOMING", "AUTO")
        await pilot.press("escape")
        assert w.state in ("cancelling", "cancelled")   # the axes decelerate before settings go back
        await _until(pilot, lambda: w.state == "cancelled")
        await pilot.pause()
        assert screen.outcome == "cancelled"
        assert "unchanged" in str(screen.query_one("#cal-step").render())
        await pilot.press("escape")                     # back to the list
        assert screen.wizard is None
    assert path.read_bytes() == original
    assert not path.with_name("mill.toml.bak").exists()
    # the runtime changes (compensation off, then on with the proposal) were undone in the engine
    assert client.engine.profile.backlash_mode == profile.backlash_mode
    assert client.engine.profile.axes["z"].backlash == pytest.approx(0.003)


async def test_tau_then_pid_designs_from_the_measured_drive(setup):
    path, profile, client = setup
    original = path.read_bytes()
    app = Host(client, profile)
    async with app.run_test(size=(140, 60)) as pilot:
        screen = app.screen
        await pilot.press("x", "down", "enter", "enter")     # wizard 2 (tau) on X; confirm its step
        w = screen.wizard
        assert w.name == "tau"
        await _until(pilot, lambda: w.state == "waiting" and w.index == 1)   # at Save
        await pilot.press("escape", "escape")           # do not save; back to the list
        assert "x" in screen.measured_drive
        await pilot.press("down", "down", "enter")      # wizard 4 (pid)
        p = screen.wizard
        assert p.name == "pid" and "x" in p.drive
        await pilot.press("enter")                      # design (nothing moves)
        await _until(pilot, lambda: p.index == 1 and p.state == "waiting")
        await pilot.press("enter")                      # the measured step
        await _until(pilot, lambda: p.index == 2 and p.state == "waiting")
        plot = str(screen.query_one("#cal-plot").render())
        assert "magnitude dB" in plot and "measured" in plot
        assert abs(p.designs["x"].tau_s - profile.sim.axes["x"].tau_s) < 0.0015
        await pilot.press("escape")
    assert path.read_bytes() == original                # nothing was saved


async def test_leaving_the_screen_mid_step_cancels_the_wizard(setup):
    path, profile, client = setup
    original = path.read_bytes()
    app = Host(client, profile, CrawlScreen)
    async with app.run_test() as pilot:
        screen = app.screen
        await pilot.press("x", "enter", "enter")       # X: the measuring step takes ~30 s of engine time
        w = screen.wizard
        await _until(pilot, lambda: w.state != "waiting" or w.index > 0)   # the confirm key was handled
        assert w.state == "running" and w.index == 0, (w.state, w.index, w.error)
        app.pop_screen()
        await pilot.pause()
        assert w.state == "cancelled"
    assert path.read_bytes() == original
    assert client.engine.profile.backlash_mode == "takeup"
    assert client.status().state == "IDLE"              # the jog was stopped


async def test_estop_during_a_step_fails_the_wizard_and_changes_nothing(setup):
    path, profile, client = setup
    original = path.read_bytes()
    app = Host(client, profile, CrawlScreen)
    async with app.run_test() as pilot:
        screen = app.screen
        await pilot.press("x", "enter", "enter")
        w = screen.wizard
        await _until(pilot, lambda: w.state != "waiting" or w.index > 0)   # the confirm key was handled
        assert w.state == "running" and w.index == 0, (w.state, w.index, w.error)
        client.command("estop")
        await _until(pilot, lambda: w.state == "failed")
        await pilot.pause()
        assert "E-stop" in w.error
        assert screen.outcome.startswith("failed")
        assert "unchanged" in str(screen.query_one("#cal-step").render())
    assert path.read_bytes() == original
    assert client.engine.profile.backlash_mode == "takeup"   # put back although the machine is in E-stop


def test_result_rows_flatten_nested_results():
    from console.ui.calibrate.results import rows
    out = dict(rows({"x": {"tau_s": 0.0295812, "steps": [{"dac": 8, "ok": True}]}, "pitch_map": [[0.0, 1.0, 2.0]] * 9,
                     "residual": None, "backlash": {"x": 0.0041, "y": 0.0036}}, "in"))
    # names with units, not keys; nothing "None"; the per-step table is the plot's, not a row
    assert out == {"X time constant tau_m (s)": "0.0295812", "map": "9 rows",
                   "residual with compensation (in)": "not measured",
                   "X backlash (in)": "0.0041", "Y backlash (in)": "0.0036"}


class WatchedScreen(PacedScreen):
    """Records the live line after every UI tick: what the machinist saw, frame by frame.

    Polling it from the test is not enough: Pilot.press waits for the app to go
    idle (up to 1 s, twice a key) and the wizard's tick keeps it busy, so on a
    fast machine the whole step ran, and its live line was cleared, inside the
    press of the confirming Enter.
    """

    def __init__(self, *args, **kw) -> None:
        super().__init__(*args, **kw)
        self.live_seen: list[tuple[str, int, str]] = []

    def _tick(self) -> None:
        super()._tick()
        w = self.wizard
        if w is not None:
            self.live_seen.append((w.state, w.index, str(self.query_one("#cal-live").render())))


async def test_results_named_progress_live_and_cleared_for_the_next_wizard(setup):
    path, profile, client = setup
    app = Host(client, profile, WatchedScreen)
    async with app.run_test(size=(160, 48)) as pilot:
        screen = app.screen
        w = await _measure_z_backlash(pilot, screen)
        running = [text for state, index, text in screen.live_seen if state == "running" and index == 0]
        # every tick of step 1 showed what it was doing; the reversals are the step's longest part
        assert running and all(text.strip() and "engine time" in text for text in running), screen.live_seen
        assert any("reversal 1 of 2" in t for t in running) and any("reversal 2 of 2" in t for t in running)
        assert str(screen.query_one("#cal-live").render()).strip() == ""   # cleared when the step ended
        table = screen.query_one("#cal-results")
        names = [str(table.get_row_at(i)[0]) for i in range(table.row_count)]
        values = [str(table.get_row_at(i)[1]) for i in range(table.row_count)]
        assert "backlash (in)" in names and "gap found by reversing (in)" in names
        assert not any("more." in n or "." in n.split(" ")[0] for n in names)
        assert "None" not in values and "not measured" in values          # the residual comes in step 2
        await pilot.press("escape")                     # cancel
        await _until(pilot, lambda: w.state == "cancelled")
        await pilot.press("escape", "down", "enter")    # back to the list; tau
        assert screen.wizard.name == "tau"
        assert screen.query_one("#cal-results").row_count == 0             # the backlash rows are gone
        assert str(screen.query_one("#cal-plot").render()).strip() == ""


@pytest.mark.parametrize("name", ["ballbar", "commission"])
async def test_ballbar_and_commission_start_from_the_screen(setup, name):
    path, profile, client = setup
    app = Host(client, profile)
    async with app.run_test(size=(160, 48)) as pilot:
        screen = app.screen
        listing = screen.query_one("#cal-list")
        listing.highlighted = [listing.get_option_at_index(i).id for i in range(listing.option_count)].index(name)
        await pilot.press("enter")
        w = screen.wizard
        assert w is not None and w.name == name and w.state == "waiting"
        moves = str(screen.query_one("#cal-moves").render())
        assert "Will move:" in moves and ("circle" in moves if name == "ballbar" else "open loop" in moves)
        await pilot.press("escape")
        assert w.state == "cancelled"


async def test_results_and_their_values_fit_on_an_80x24_screen(setup):
    path, profile, client = setup
    app = Host(client, profile, WatchedScreen)
    async with app.run_test(size=(80, 24)) as pilot:
        screen = app.screen
        w = await _measure_z_backlash(pilot, screen)
        await pilot.pause()
        table = screen.query_one("#cal-results")
        assert table.row_count
        # both columns inside the table's visible width: the value is on screen, not scrolled off to the right
        used = sum(column.get_render_width(table) for column in table.columns.values())
        assert used <= table.scrollable_content_region.width, (used, table.scrollable_content_region.width)
        await pilot.press("escape")
        await _until(pilot, lambda: w.state == "cancelled")

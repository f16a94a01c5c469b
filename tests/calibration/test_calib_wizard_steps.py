"""The wizard step machinery: nothing runs before confirmation; cancel and failure undo; Save writes atomically."""

from dataclasses import dataclass, field

import pytest

from console.calibration.driver import Driver
from console.calibration.machine import command
from console.calibration.wizard import Step, Wizard, WizardError
from console.engine.api import Ack, Status, TaskState
from console.profile import load_profile


@dataclass
class FakeClient:
    """Records commands; `moving` makes the status say JOG (what a cancel must wait out)."""

    refuse: set = field(default_factory=set)
    sent: list = field(default_factory=list)
    slept: float = 0.0
    moving: bool = False

    def command(self, name, **args):
        self.sent.append((name, args))
        return Ack(len(self.sent), name not in self.refuse, "no" if name in self.refuse else "")

    def status(self):
        return Status(state=TaskState.JOG if self.moving else TaskState.IDLE)

    def sleep(self, s):
        self.slept += s
        self.moving = False          # the axis comes to rest once time passes

    def cycles(self, n):             # looks like a virtual client to the Driver
        pass


class TwoSteps(Wizard):
    name = "two"

    def build_steps(self):
        return [Step("First", "X moves a little", self._first), Step("Second", "", self._second)]

    def _first(self):
        command(self.client, "jog_increment", axis="x", step=0.1)
        self.on_cancel(lambda: self.client.command("set_axis", axis="x", backlash=0.0))
        self.client.moving = True
        yield 0.5
        self.done_first = True

    def _second(self):
        command(self.client, "set_axis", axis="x", kd=0.03)
        yield 0.1

    def updates(self):
        return {"axes.x.backlash": 0.0123}


@pytest.fixture
def profile_path(lc30a_copy):
    return lc30a_copy()


def test_nothing_runs_before_confirmation(profile_path):
    client = FakeClient()
    w = TwoSteps(client, load_profile(profile_path), save=False)
    assert w.pump() is None and client.sent == [] and w.state == "waiting"
    assert w.step.moves == "X moves a little"
    w.confirm()
    assert w.pump() == 0.5 and client.sent[0][0] == "jog_increment"


def test_run_to_end_saves_atomically(profile_path):
    w = TwoSteps(FakeClient(), load_profile(profile_path), save=True)
    assert [s.title for s in w.steps][-1] == "Save to the profile"
    original = profile_path.read_bytes()
    assert w.run_to_end() == "done"
    assert load_profile(profile_path).axes["x"].backlash == 0.0123
    assert profile_path.with_name(profile_path.name + ".bak").read_bytes() == original
    assert w.saved_path == profile_path


def test_declining_a_step_cancels_and_undoes(profile_path):
    client = FakeClient()
    w = TwoSteps(client, load_profile(profile_path), save=True)
    original = profile_path.read_bytes()
    assert w.run_to_end(confirm=lambda step: step.title != "Second") == "cancelled"
    assert ("set_axis", {"axis": "x", "backlash": 0.0}) in client.sent
    assert profile_path.read_bytes() == original


def test_cancel_while_moving_waits_for_rest_before_undoing(profile_path):
    client = FakeClient()
    w = TwoSteps(client, load_profile(profile_path), save=True)
    w.confirm()
    w.pump()                                      # the axis is moving now
    w.cancel()
    assert w.state == "cancelling"
    assert not any(n == "set_axis" for n, _ in client.sent)
    assert ("jog_stop", {}) in client.sent
    Driver(w).tick()
    assert w.state == "cancelled"
    assert client.sent[-1] == ("set_axis", {"axis": "x", "backlash": 0.0})


def test_an_engine_refusal_fails_the_wizard_and_undoes(profile_path):
    client = FakeClient(refuse={"set_axis"})
    w = TwoSteps(client, load_profile(profile_path), save=True)
    original = profile_path.read_bytes()
    assert w.run_to_end() == "failed"
    assert "refused set_axis" in w.error
    assert any("undo refused" in line for line in w.log)   # the refusal of the undo is reported too
    assert profile_path.read_bytes() == original


def test_save_with_a_bad_value_fails_and_writes_nothing(profile_path):
    class Bad(TwoSteps):
        def updates(self):
            return {"axes.x.gain_factor": 9.0}        # outside 0.5..2.0: the strict loader refuses
    w = Bad(FakeClient(), load_profile(profile_path), save=True)
    original = profile_path.read_bytes()
    assert w.run_to_end() == "failed"
    assert "gain_factor" in w.error
    assert profile_path.read_bytes() == original


def test_wizard_error_is_an_exception_with_the_reason():
    with pytest.raises(WizardError, match="refused jog"):
        command(FakeClient(refuse={"jog"}), "jog", axis="x", direction=1)

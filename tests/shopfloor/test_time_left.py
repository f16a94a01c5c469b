"""Estimated time left: the verify estimate less the engine time spent running; holds and stops do not count."""

from console.engine.api import AutoState, Status, TaskState
from console.shopfloor.time_left import UNKNOWN, TimeLeft


def _st(t, state=TaskState.AUTO, auto=AutoState.RUNNING, name="/x/part.ngc"):
    return Status(time_s=t, state=state, auto_state=auto, program_name=name)


def test_running_time_counts_and_holds_do_not():
    left = TimeLeft()
    assert left.update(_st(0.0)) == UNKNOWN                      # nothing announced
    left.announce("/x/part.ngc", 10.0)
    assert left.update(_st(1.0)) == 10.0
    assert left.update(_st(4.0)) == 7.0
    assert left.update(_st(9.0, auto=AutoState.HELD)) == 7.0    # 5 s on hold: no time spent
    assert left.update(_st(10.0)) == 7.0                         # running again from here
    assert left.update(_st(12.0)) == 5.0
    assert left.update(_st(30.0)) == 0.0                         # never below zero


def test_another_program_has_no_estimate():
    left = TimeLeft()
    left.announce("/x/part.ngc", 10.0)
    assert left.update(_st(1.0, name="/y/other.ngc")) == UNKNOWN

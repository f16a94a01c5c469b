"""Issue 20: the longest gap between frames sent to the card, per state, per run, and its warning (fake clock)."""

from __future__ import annotations

import pytest

from console.cards.sim import SimCard
from console.engine import AutoState as A, TaskState as S, connect
from console.engine.dispatch import handle
from console.engine.frame_gap import GAP_LABELS, FrameGaps, gaps_by_label
from console.profile import load_profile


class FakeClock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def _sent(gaps, clock, dt, state, auto=A.NONE):
    clock.t += dt
    return gaps.sent(state, auto)


def test_a_gap_is_charged_to_the_state_it_began_in_and_warned_above_half_the_watchdog():
    clock = FakeClock()
    gaps = FrameGaps(0.5 * 0.033, clock)
    assert _sent(gaps, clock, 0.0, S.IDLE) == 0.0                 # the first frame starts the count
    assert _sent(gaps, clock, 0.0067, S.IDLE) == 0.0
    assert _sent(gaps, clock, 0.0067, S.AUTO, A.STOPPED) == 0.0   # IDLE -> AUTO:STOPPED: charged to IDLE
    # 20 ms after the frame sent while stopped at M0: the command (resume) moved the state on
    assert _sent(gaps, clock, 0.020, S.AUTO, A.RUNNING) == pytest.approx(0.020)
    assert gaps.began_in == "AUTO:STOPPED"
    text = gaps.warning_text(0.020)
    assert "20.0 ms in AUTO:STOPPED" in text and "watchdog (33 ms)" in text
    by_state = gaps_by_label(gaps.by_state_ms())
    assert by_state == {"IDLE": pytest.approx(6.7), "AUTO:STOPPED": pytest.approx(20.0)}
    assert gaps.max_s == pytest.approx(0.020) and gaps.warnings == 1


def test_since_start_and_per_run_are_kept_apart_and_a_pause_is_no_gap():
    clock = FakeClock()
    gaps = FrameGaps(None, clock)                                 # no watchdog: measured, never warned
    _sent(gaps, clock, 0.0, S.HOMING)
    assert _sent(gaps, clock, 0.050, S.HOMING) == 0.0
    gaps.new_run()
    _sent(gaps, clock, 0.007, S.AUTO, A.RUNNING)
    assert gaps.run_max_s == pytest.approx(0.007) and gaps.max_s == pytest.approx(0.050)
    gaps.pause()
    _sent(gaps, clock, 5.0, S.AUTO, A.RUNNING)                    # the virtual client's caller waited
    assert gaps.max_s == pytest.approx(0.050) and gaps.warnings == 0


def test_warnings_are_held_back_to_one_a_second_and_counted():
    clock = FakeClock()
    gaps = FrameGaps(0.010, clock)
    _sent(gaps, clock, 0.0, S.JOG)
    reported = [_sent(gaps, clock, 0.015, S.JOG) for _ in range(10)]
    assert reported[0] == pytest.approx(0.015) and not any(reported[1:])
    assert gaps.warnings == 10 and gaps.held_back == 9
    texts = []
    for _ in range(70):                                           # 1.05 s more of them
        if _sent(gaps, clock, 0.015, S.JOG):
            texts.append(gaps.warning_text(0.015))
    assert len(texts) == 1 and "more since the last warning" in texts[0]
    held = int(texts[0].split("; ")[1].split()[0])
    assert held == gaps.warnings - 2 - gaps.held_back              # all but the two reported


def test_every_task_state_has_a_label_and_the_status_carries_the_figures():
    assert len(set(GAP_LABELS)) == len(GAP_LABELS)
    assert {"IDLE", "HOMING", "JOG", "MDI:RUNNING", "AUTO:HELD", "AUTO:STEP_WAIT", "AUTO:STOPPED"} <= set(GAP_LABELS)
    profile = load_profile("lc30a")
    client = connect(profile, card=SimCard(profile))
    try:
        client.sleep(0.1)
        st = client.status()
        assert st.max_frame_gap_ms > 0 and dict(st.frame_gaps_ms).keys() == {"ESTOP"}
        assert st.max_frame_gap_ms == pytest.approx(dict(st.frame_gaps_ms)["ESTOP"], abs=0.01)
    finally:
        client.close()


class WatchdogCard(SimCard):
    """A SimCard that says it has a card watchdog (as the SerialCard does)."""

    watchdog_s = 0.033


def test_a_slow_command_between_two_samples_is_warned_naming_the_task_state():
    profile = load_profile("lc30a")
    client = connect(profile, card=WatchdogCard(profile))
    eng = client.engine
    clock = FakeClock()
    eng.frame_gaps.clock = clock
    try:
        for _ in range(3):
            clock.t += profile.period_s
            client.cycles(1)
        assert eng.frame_gaps.warnings == 0
        assert handle(eng, "estop_reset", {}) == (True, "")
        eng.frame_gaps._last_s = clock.t                       # the same sleep() goes on
        clock.t += 0.030                                       # the command took 30 ms
        eng.cycle((eng.sample + 1) * eng.period_s)
        warnings = [e for e in client.events() if e.kind == "warning"]
        assert len(warnings) == 1 and "30.0 ms in ESTOP" in warnings[0].text
        assert warnings[0].data["state"] == "ESTOP" and warnings[0].data["gap_ms"] == pytest.approx(30.0)
        assert client.status().max_frame_gap_ms == pytest.approx(30.0)
    finally:
        client.close()


def test_the_status_figures_follow_every_new_longest_gap():
    """status_ms() is cached between changes: a longer gap, in the run or in one state, shows at once."""
    clock = FakeClock()
    gaps = FrameGaps(None, clock)
    _sent(gaps, clock, 0.0, S.IDLE)
    _sent(gaps, clock, 0.004, S.IDLE)
    first = gaps.status_ms()
    assert first[:2] == (pytest.approx(4.0), pytest.approx(4.0)) and gaps.status_ms() is first
    _sent(gaps, clock, 0.003, S.JOG)                  # shorter: nothing changes
    assert gaps.status_ms() is first
    _sent(gaps, clock, 0.002, S.JOG)                  # the first gap begun in JOG: that state's figure
    assert gaps_by_label(gaps.status_ms()[2:]) == {"IDLE": pytest.approx(4.0), "JOG": pytest.approx(2.0)}
    gaps.new_run()
    assert gaps.status_ms()[1] == 0.0
    _sent(gaps, clock, 0.009, S.JOG)
    assert gaps.status_ms()[:2] == (pytest.approx(9.0), pytest.approx(9.0))
    assert len(gaps.status_ms()) == 2 + len(GAP_LABELS)


def test_a_warned_gap_says_where_in_the_loop_its_time_went():
    """The real-clock loop marks its steps: a gap's warning splits it by step, with the CPU time of it."""
    from console.engine.frame_gap import COLLECTOR, COMMANDS, PUBLISH, SLEEP
    clock, cpu = FakeClock(), FakeClock()
    gaps = FrameGaps(0.010, clock, cpu_clock=cpu)
    _sent(gaps, clock, 0.0, S.IDLE)
    gaps.command = "program_end"
    for step, dt in ((COMMANDS, 0.030), (PUBLISH, 0.001), (COLLECTOR, 0.0), (SLEEP, 0.004)):
        clock.t += dt
        gaps.mark(step)
    gaps.late_s = 0.0
    cpu.t += 0.031
    assert _sent(gaps, clock, 0.002, S.IDLE) == pytest.approx(0.037)
    text = gaps.warning_text(0.037)
    assert "[commands (program_end) 30.0, publish 1.0, collector 0.0, sleep 4.0, cycle 2.0 ms" in text
    assert "woke 0.0 ms late; CPU 31.0 ms]" in text
    # the OS did not run the engine: the time is in the sleep, woken late, with almost no CPU
    gaps.command = ""
    gaps._warned_at_s = None
    clock.t += 0.001
    gaps.mark(PUBLISH)
    clock.t += 0.045
    gaps.mark(SLEEP)
    gaps.late_s = 0.040
    cpu.t += 0.0005
    assert _sent(gaps, clock, 0.001, S.HOMING) == pytest.approx(0.047)
    assert "[publish 1.0, sleep 45.0, cycle 1.0 ms; woke 40.0 ms late; CPU 0.5 ms]" in gaps.warning_text(0.047)


def test_the_cpu_time_of_a_gap_comes_from_the_loop_reading_no_clock_per_frame():
    """The real-clock loop reads thread_time at each sample's start and hands it over (cpu_s): sent() makes
    no syscall of its own; with neither a CPU clock nor a reading the warning says nothing of the CPU."""
    clock = FakeClock()
    gaps = FrameGaps(0.010, clock)
    gaps.cpu_s = 7.0
    _sent(gaps, clock, 0.0, S.IDLE)
    gaps.cpu_s = 7.004
    assert _sent(gaps, clock, 0.030, S.IDLE) == pytest.approx(0.030)
    assert "CPU 4.0 ms" in gaps.warning_text(0.030)
    silent = FrameGaps(0.010, clock)
    _sent(silent, clock, 0.0, S.IDLE)
    assert _sent(silent, clock, 0.030, S.IDLE) == pytest.approx(0.030)
    assert "CPU" not in silent.warning_text(0.030)

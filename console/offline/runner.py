"""The offline runner: planner + CLU + SimCard, one sample at a time on a virtual clock, deterministic.

Each sample, in the engine's order: read the card (positions at t_k), advance
the planner to t_k, run the CLU, write the card (the DAC holds over
t_k..t_k+1 while the plant advances). After the planner is done the loop
runs `settle_s` more with the final reference so overshoot and the final
position show.
"""

from __future__ import annotations

import math
import time

import numpy as np

from console.cards.sim import SimCard
from console.offline.axis_limits import limits_exceeded
from console.offline.contour import contour_errors
from console.offline.reference import reference_figures
from console.offline.result import SimResult, Trace, per_axis
from console.profile import AXES
from console.servo import Clu

SETTLE_S = 0.5            # ~18 closed-loop time constants on lc30a
MAX_SIM_S = 24 * 3600.0   # a run that never ends is cut here


def model_feedforward(profile, clu: Clu) -> None:
    """FF1 = 1/Kt and FF2 = tau_m/Kt per axis, from the profile's nominal model (gain factor divided out)."""
    for i, a in enumerate(AXES):
        m = profile.axis_model(a)
        k = m.kt_per_s * profile.axes[a].gain_factor
        clu.set_axis(i, ff1=1.0 / k, ff2=m.tau_s / k)


def default_start(profile) -> tuple[float, float, float]:
    if profile.sim is not None:
        return tuple(float(profile.sim.axes[a].start) for a in AXES)
    return tuple(0.5 * (profile.axes[a].soft_min + profile.axes[a].soft_max) for a in AXES)


def make_planner(profile, blocks, start, dialect=None):
    from console.motion import Planner
    return Planner(profile, blocks, start, dialect=dialect)


def simulate(profile, blocks, *, start=None, ff=False, trace=False, dialect=None, planner=None,
             settle_s=SETTLE_S, contour_source="table", card=None, estimate=True,
             dac_error_feedback=True, max_sim_s=MAX_SIM_S) -> SimResult:
    """Run `blocks` on the simulated mill; figures as the `simulate --json` object.

    contour_source "table" measures the true table position (what the cut
    shows, backlash and all); "encoder" what the encoders show and "motor"
    the true motor-side position (unquantised), both less the planner's
    backlash offset: the controller alone, as the seed's software test (§4.3).
    """
    start = default_start(profile) if start is None else tuple(float(v) for v in start)
    card = card if card is not None else SimCard(profile, start=start)
    planner = planner if planner is not None else make_planner(profile, blocks, start, dialect)
    clu = Clu(profile, dac_error_feedback=dac_error_feedback)
    if ff:
        model_feedforward(profile, clu)
    clu.reset(card.read().counters, card.power_on_counts())
    wall0 = time.perf_counter()
    extended = contour_source != "table"
    rec, planned = _loop(profile, planner, card, clu, ff, settle_s, extended, max_sim_s)
    path_end = _final_path(planner)
    wall = time.perf_counter() - wall0
    result = _result(profile, blocks, start, rec, planned, wall, trace, contour_source, card, path_end,
                     planned_cut=planned is None)
    moving = rec[:planned] if planned is not None else rec     # the reference's own samples (no settle)
    result.reference = reference_figures(blocks, start, np.array([r[12] for r in moving], dtype=np.int64),
                                         np.array([r[0:3] for r in moving]).reshape(-1, 3),
                                         np.array([r[-3:] for r in moving]).reshape(-1, 3), profile.sample_hz)
    ref = result.reference
    ref["limits_exceeded"] = limits_exceeded(profile, ref["max_axis_velocity"], ref["max_axis_acceleration"])
    planned_s = (len(rec) if planned is None else planned) * profile.period_s
    result.estimated_time_s = _estimate(profile, blocks, start, planned_s, dialect) if estimate else planned_s
    return result


def _loop(profile, planner, card, clu, ff, settle_s, extended, max_sim_s):
    """The sample loop; returns per-sample rows and the number of planner samples.

    An M0/M1 stop is resumed at once (no operator offline). The planner's
    plain-float `ref_tuple` is used when it has one (cheaper than arrays).
    A row is (ref xyz, CLU counts xyz, table xyz, dac xyz, block index), then
    (motor xyz) when `extended`, then path_ref xyz; units are converted afterwards.
    """
    c0, c1, c2 = clu.counts_per_unit.tolist()
    settle = int(math.ceil(settle_s * profile.sample_hz))
    limit = int(max_sim_s * profile.sample_hz)
    p0, p1, p2 = card.plants
    rows = []
    append = rows.append
    update = clu.update_list
    read, write = card.read, card.write
    actual = clu._actual                       # read-only view of the CLU's unwrapped counts
    tick = planner.tick
    has_tuple = hasattr(type(planner), "ref_tuple")
    has_path_tuple = hasattr(type(planner), "path_ref_tuple")
    stopped = _stopped_state()
    planned = None
    k = 0
    while k < limit:
        reading = read()
        tx, ty, tz = p0.table_pos, p1.table_pos, p2.table_pos
        if extended:
            mx, my, mz = p0.motor_pos, p1.motor_pos, p2.motor_pos
        if planned is None:
            if not tick():
                planned = k
            elif planner.state is stopped:
                planner.resume()
        rx, ry, rz = planner.ref_tuple if has_tuple else planner.ref.tolist()
        if ff:
            v, a = planner.vel.tolist(), planner.acc.tolist()
            dac = update(reading.counters, (rx * c0, ry * c1, rz * c2), (v[0] * c0, v[1] * c1, v[2] * c2),
                         (a[0] * c0, a[1] * c1, a[2] * c2))
        else:
            dac = update(reading.counters, (rx * c0, ry * c1, rz * c2))
        write(dac, True)
        px, py, pz = planner.path_ref_tuple if has_path_tuple else planner.path_ref.tolist()
        if extended:
            append((rx, ry, rz, actual[0], actual[1], actual[2], tx, ty, tz, dac[0], dac[1], dac[2],
                    planner.block_index, mx, my, mz, px, py, pz))
        else:
            append((rx, ry, rz, actual[0], actual[1], actual[2], tx, ty, tz, dac[0], dac[1], dac[2],
                    planner.block_index, px, py, pz))
        k += 1
        if planned is not None and k >= planned + settle:
            break
        if not k & 1023:
            planner.pop_events()
    return rows, planned


def _stopped_state():
    try:
        from console.motion import PlannerState
        return PlannerState.STOPPED
    except ImportError:
        return object()


def _final_path(planner) -> np.ndarray:
    return np.asarray(planner.path_ref, dtype=float)


def _result(profile, blocks, start, rows, planned, wall, want_trace, contour_source, card, path_end,
            planned_cut=False) -> SimResult:
    n = len(rows)
    width = 19 if contour_source != "table" else 16
    arr = np.array(rows, dtype=float).reshape(n, width)
    cpu = np.array([profile.axes[a].counts_per_unit for a in AXES])
    ref, actual, table = arr[:, 0:3], arr[:, 3:6] / cpu, arr[:, 6:9]
    motor = arr[:, 13:16] if width == 19 else None
    path_ref = arr[:, width - 3:width]
    block_index = arr[:, 12].astype(np.int64)
    points = {"table": table, "encoder": actual, "motor": motor}[contour_source]
    if contour_source != "table":
        points = points - (ref - path_ref)      # the table is where the motor is, less the backlash offset
    contour = contour_errors(blocks, start, block_index, points, feed_only=True)
    cutting = contour[~np.isnan(contour)]
    ferr = np.abs(ref - actual).max(axis=0) if n else np.zeros(3)
    final_table = np.array(card.true_table_pos())
    problems = _problems(profile, _limit_made(profile, table), ferr, planned_cut)
    trace = None
    if want_trace:
        trace = Trace(np.arange(n) * profile.period_s, ref, path_ref, actual, table,
                      arr[:, 9:12].astype(np.int64), block_index, contour, motor)
    return SimResult(
        ok=not problems, samples=n, sim_time_s=n * profile.period_s, wall_time_s=wall,
        estimated_time_s=0.0,
        max_following_error=per_axis(ferr),
        max_contour_error=float(np.abs(cutting).max()) if cutting.size else 0.0,
        rms_contour_error=float(np.sqrt(np.mean(cutting ** 2))) if cutting.size else 0.0,
        final_position_error=per_axis(final_table - path_end), units=profile.units,
        problems=problems, trace=trace)


def _limit_made(profile, table: np.ndarray) -> np.ndarray:
    """Per sample: was any limit switch made (as SimCard.read() reports them)?"""
    made = np.zeros(len(table), dtype=bool)
    if profile.sim is None:
        return made
    for i, a in enumerate(AXES):
        s = profile.sim.axes[a]
        made |= (table[:, i] <= s.limit_min) | (table[:, i] >= s.limit_max)
    return made


def _problems(profile, limit_made, ferr, planned_cut=False) -> list[str]:
    out = []
    if len(limit_made) and limit_made.any():
        out.append("a limit switch was made (the engine would have stopped)")
    if planned_cut:
        out.append("the run was cut at the time limit before the program ended")
    for a, e in zip(AXES, ferr):
        if e > profile.ferror:
            out.append(f"{a} following error {e:.6g} exceeded the trip level {profile.ferror:g}")
    return out


def _estimate(profile, blocks, start, planned_s, dialect) -> float:
    try:
        from console.motion import estimate_time_s
        return float(estimate_time_s(profile, blocks, start, dialect))
    except ImportError:
        return planned_s

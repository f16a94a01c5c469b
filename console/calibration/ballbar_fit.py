"""Ballbar fit (ISO 230-4 circular test): radial deviation of a CW and a CCW circle -> the machine's errors.

Each run's radial deviation dr(theta) = |p - c| - R is fitted by least squares
with terms whose shapes are those of the errors a ballbar diagnoses:

- 1, cos, sin: mean radius error and centre offset (the set-up, removed);
- cos 2theta: scale mismatch of the two axes (x = (1 + ex) x_nominal gives
  R (ex - ey)/2 cos 2theta);
- sin 2theta: squareness (x + a y gives a R/2 sin 2theta, the same in both
  directions) and servo mismatch (an axis lagging the other by dt gives
  v dt/2 sin 2theta, whose sign follows the direction of travel);
- cos theta while the first axis moves -, sin theta while the second moves -:
  its backlash b (moving -, the table stays b above the screw), a step of b at
  each reversal of that axis.

Reversal spikes are what is left, near each reversal, once the fitted shape
is taken off: the peak of the residual within a few degrees after the axis
reverses (friction and the loop's lag make the table stick there).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from console.calibration.tau_fit import golden_min

SPIKE_WINDOW_RAD = np.radians(8.0)     # after a reversal, where a stick-slip spike shows


@dataclass(frozen=True)
class RunFit:
    direction: int              # +1 counter-clockwise (theta increasing), -1 clockwise
    theta: np.ndarray           # rad, of each sample
    dr: np.ndarray              # radial deviation from the nominal radius, units
    coef: dict                  # term -> fitted value (units)
    residual: np.ndarray        # dr less the fitted shape
    circularity: float          # max - min of dr about the fitted centre (ISO 230-4 G)
    spikes: tuple[float, float]  # per plane axis: mean peak residual after its reversals

    @property
    def radial_min(self) -> float:
        return float(self.dr.min())

    @property
    def radial_max(self) -> float:
        return float(self.dr.max())


def fit_run(p1: np.ndarray, p2: np.ndarray, centre: tuple[float, float], radius: float) -> RunFit:
    """Fit one run given the plane coordinates of every sample (in time order).

    A linear encoder reads from its own zero, not the machine's (homing sets
    that), so the centre is first found from the points themselves (an
    algebraic least-squares circle), as a ballbar's pivot is wherever it was
    set up; `centre` is only the starting guess of where the points lie.
    """
    u = np.asarray(p1, float) - centre[0]
    w = np.asarray(p2, float) - centre[1]
    du, dw = circle_centre(u, w)
    u, w = u - du, w - dw
    theta = np.unwrap(np.arctan2(w, u))
    direction = 1 if theta[-1] >= theta[0] else -1
    dr = np.hypot(u, w) - radius
    # which way each axis moves at each sample (from the nominal circle, so noise cannot flip it)
    moving1_neg = -np.sin(theta) * direction < 0
    moving2_neg = np.cos(theta) * direction < 0
    lost1 = _from_reversal(radius * np.cos(theta), moving1_neg)
    lost2 = _from_reversal(radius * np.sin(theta), moving2_neg)
    fixed = {"mean": np.ones_like(theta), "cx": np.cos(theta), "cy": np.sin(theta),
             "c2": np.cos(2 * theta), "s2": np.sin(2 * theta)}

    def solve(b1: float, b2: float):
        shape = (_lost_motion(b1, lost1, moving1_neg) * np.cos(theta)
                 + _lost_motion(b2, lost2, moving2_neg) * np.sin(theta))
        matrix = np.column_stack(list(fixed.values()))
        values, *_ = np.linalg.lstsq(matrix, dr - shape, rcond=None)
        residual = dr - shape - matrix @ values
        return float(residual @ residual), values, residual

    b1, b2 = _linear_backlash(theta, dr, fixed, moving1_neg, moving2_neg)
    span = 0.25 * radius
    for _ in range(3):                  # coordinate descent: each b is a 1-D search with the rest linear
        b1 = golden_min(lambda b: solve(b, b2)[0], b1 - span, b1 + span)
        b2 = golden_min(lambda b: solve(b1, b)[0], b2 - span, b2 + span)
        span *= 0.2
    _, values, residual = solve(b1, b2)
    coef = dict(zip(fixed, (float(v) for v in values)))
    coef.update(b1=b1, b2=b2)
    about_centre = dr - coef["cx"] * fixed["cx"] - coef["cy"] * fixed["cy"]
    spikes = (_spike(theta, residual, moving1_neg), _spike(theta, residual, moving2_neg))
    return RunFit(direction, theta, dr, coef, residual, float(about_centre.max() - about_centre.min()), spikes)


def _from_reversal(pos: np.ndarray, moving_neg: np.ndarray) -> np.ndarray:
    """Distance each sample's nominal position has come since that axis last reversed.

    Before the first reversal in the record the axis has come a long way (the
    lead-in quarter): the gap is taken up.
    """
    out = np.full_like(pos, np.inf)
    ref = None
    for k in range(1, len(pos)):
        if moving_neg[k] != moving_neg[k - 1]:
            ref = pos[k - 1]
        if ref is not None:
            out[k] = abs(pos[k] - ref)
    return out


def _lost_motion(b: float, since: np.ndarray, moving_neg: np.ndarray) -> np.ndarray:
    """Table less command along the axis for lost motion b: moving -, the table lags up to b above.

    After a reversal the screw crosses the gap before the table follows: moving
    - the table stays put until the screw is b below it (offset min(b, d));
    moving + it stays until the screw catches up (offset b - min(b, d)). A
    negative b (over-compensation) has the same shape mirrored.
    """
    mag = abs(b)
    taken = np.minimum(mag, since)
    offset = np.where(moving_neg, taken, mag - taken)
    return offset if b >= 0 else -offset


def _linear_backlash(theta, dr, fixed, moving1_neg, moving2_neg) -> tuple[float, float]:
    """A first guess: the lost motion as plain steps at the reversals (linear in b)."""
    steps = [np.cos(theta) * moving1_neg, np.sin(theta) * moving2_neg]
    matrix = np.column_stack(list(fixed.values()) + steps)
    values, *_ = np.linalg.lstsq(matrix, dr, rcond=None)
    return float(values[-2]), float(values[-1])


def circle_centre(u: np.ndarray, w: np.ndarray) -> tuple[float, float]:
    """Centre of the least-squares circle through the points (Kasa: u^2 + w^2 = 2au + 2bw + c, linear)."""
    matrix = np.column_stack([2.0 * u, 2.0 * w, np.ones_like(u)])
    (a, b, _), *_ = np.linalg.lstsq(matrix, u * u + w * w, rcond=None)
    return float(a), float(b)


def _spike(theta: np.ndarray, residual: np.ndarray, moving_neg: np.ndarray) -> float:
    """Mean over the reversals of the largest |residual| (signed) in the window after each."""
    flips = np.flatnonzero(moving_neg[1:] != moving_neg[:-1]) + 1
    peaks = []
    for k in flips:
        window = np.abs(theta - theta[k]) <= SPIKE_WINDOW_RAD
        window[:k] = False
        if window.any():
            idx = np.flatnonzero(window)
            peaks.append(residual[idx[np.argmax(np.abs(residual[idx]))]])
    return float(np.mean(peaks)) if peaks else 0.0


@dataclass(frozen=True)
class BallbarReport:
    radius: float
    feed_per_min: float
    circularity: float                   # the larger of the two runs
    backlash: tuple[float, float]        # per plane axis, units
    reversal_spike: tuple[float, float]  # per plane axis, units
    servo_mismatch_ms: float             # lag of the first axis less the second's
    squareness_urad: float               # > 0: the axes closer than 90 degrees
    scale_mismatch_ppm: tuple[float, float]   # per plane axis, about their mean
    radial_deviation: tuple[float, float]     # min, max of dr over both runs (ISO 230-4 F)


def combine(ccw: RunFit, cw: RunFit, radius: float, feed_per_min: float) -> BallbarReport:
    """The two runs' fits -> the diagnosis; direction-dependent and -independent parts separated."""
    speed = feed_per_min / 60.0
    mean = {k: 0.5 * (ccw.coef[k] + cw.coef[k]) for k in ccw.coef}
    s2_servo = 0.5 * (ccw.coef["s2"] - cw.coef["s2"])         # flips with the direction of travel
    lag_s = 2.0 * s2_servo / speed if speed > 0 else 0.0
    scale = mean["c2"] / radius                               # (ex - ey) / 2
    return BallbarReport(
        radius=radius, feed_per_min=feed_per_min,
        circularity=max(ccw.circularity, cw.circularity),
        backlash=(mean["b1"], mean["b2"]),
        reversal_spike=tuple(0.5 * (a + b) for a, b in zip(ccw.spikes, cw.spikes)),
        servo_mismatch_ms=1000.0 * lag_s,
        squareness_urad=1e6 * 2.0 * mean["s2"] / radius,
        scale_mismatch_ppm=(1e6 * scale, -1e6 * scale),
        radial_deviation=(min(ccw.radial_min, cw.radial_min), max(ccw.radial_max, cw.radial_max)),
    )

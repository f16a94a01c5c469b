"""The profile's per-axis limits and which of them a run's planned path went over (simulate's limits_exceeded)."""

from __future__ import annotations

from console.profile import AXES

REL_SLACK = 1e-6    # figures are sample differences of floats: a path exactly at its limit is not over it


def axis_velocity_limits(profile) -> dict[str, float]:
    """Units/min per axis: the axis's own max_feed, else the fastest the path may go (feed or rapid)."""
    fastest = max(profile.max_feed, profile.rapid_feed)
    return {a: profile.axes[a].max_feed or fastest for a in AXES}


def axis_acceleration_limits(profile) -> dict[str, float]:
    """Units/s^2 per axis: the axis's own max_accel, else the path's (the larger of accel and decel).

    With no axis limit (max_accel 0) the seed's G61.1 trapezoid accelerates at
    ACL and brakes at DCL along the path: an axis is over only past the larger.
    """
    path = max(profile.accel, profile.decel)
    return {a: profile.axes[a].max_accel or path for a in AXES}


def limits_exceeded(profile, velocity: dict, acceleration: dict) -> list[dict]:
    """One entry per axis and quantity over the profile's limit: {axis, quantity, value, limit}; [] when none."""
    out = []
    for quantity, got, limits in (("velocity", velocity, axis_velocity_limits(profile)),
                                  ("acceleration", acceleration, axis_acceleration_limits(profile))):
        for a in AXES:
            if got[a] > limits[a] * (1 + REL_SLACK):
                out.append({"axis": a, "quantity": quantity, "value": float(got[a]), "limit": float(limits[a])})
    return out

"""Arc centres and checks as LinuxCNC's interp_arc.cc does them, plus the seed's unsigned I/J sign search."""

from __future__ import annotations

import math

from console.gcode.errors import BlockError

# plane -> (first axis, second axis, normal axis) indices; (first, second) is right-handed about the normal
PLANE_AXES = {170: (0, 1, 2), 180: (2, 0, 1), 190: (1, 2, 0)}
# plane -> (offset letter for the first axis, for the second, the letter normal to the plane)
PLANE_OFFSETS = {170: ("I", "J", "K"), 180: ("K", "I", "J"), 190: ("J", "K", "I")}
PLANE_NAMES = {170: ("X", "Y"), 180: ("Z", "X"), 190: ("Y", "Z")}
REL_TOLERANCE = 0.001           # LinuxCNC spiral_rel_tolerance: 0.1 % of the larger radius
TINY = 1e-12


def check_ijk(s1: float, s2: float, e1: float, e2: float, c1: float, c2: float, tol: float,
              col: int, show) -> None:
    """Centre format: reject a zero radius, or start and end radii that differ beyond tolerance."""
    r1 = math.hypot(c1 - s1, c2 - s2)
    r2 = math.hypot(c1 - e1, c2 - e2)
    if r1 < 0.1 * tol or r2 < 0.1 * tol:
        raise BlockError("E019", col, f"arc has zero radius (centre on the {'start' if r1 < 0.1 * tol else 'end'}"
                                      " point): check I, J, K")
    abs_err = abs(r1 - r2)
    if abs_err > 100.0 * tol or (abs_err > tol and abs_err / max(r1, r2) > REL_TOLERANCE):
        raise BlockError("E018", col, f"arc radius to the end ({show(r2)}) differs from the radius to the start "
                                      f"({show(r1)}) by {show(abs_err)}, more than the {show(tol)} allowed: "
                                      "check the end point and I, J, K")


def centre_r(s1: float, s2: float, e1: float, e2: float, radius: float, clockwise: bool, tol: float,
             col: int, show) -> tuple[float, float]:
    """R format: positive R is the arc up to 180 degrees, negative R the longer one (LinuxCNC arc_data_r)."""
    if e1 == s1 and e2 == s2:
        raise BlockError("E020", col, "R-format arc ends where it starts: a full circle needs I, J, K")
    abs_radius = abs(radius)
    if abs_radius == 0.0:
        raise BlockError("E019", col, "arc has zero radius: R0")
    mid1, mid2 = (e1 + s1) / 2.0, (e2 + s2) / 2.0
    half = math.hypot(mid1 - e1, mid2 - e2)
    if half - abs_radius > tol:
        raise BlockError("E021", col, f"arc radius R{show(radius)} is too small to reach the end point "
                                      f"(half the distance is {show(half)})")
    if half / abs_radius > 1.0 - TINY:
        half = abs_radius
    if (clockwise and radius > 0) or (not clockwise and radius < 0):
        theta = math.atan2(e2 - s2, e1 - s1) - math.pi / 2
    else:
        theta = math.atan2(e2 - s2, e1 - s1) + math.pi / 2
    offset = abs_radius * math.cos(math.asin(half / abs_radius))
    return mid1 + offset * math.cos(theta), mid2 + offset * math.sin(theta)


def sweep_rad(s1: float, s2: float, e1: float, e2: float, c1: float, c2: float, clockwise: bool) -> float:
    """Angle swept from start to end about the centre in the arc's direction, in (0, 2 pi]."""
    a0 = math.atan2(s2 - c2, s1 - c1)
    a1 = math.atan2(e2 - c2, e1 - c1)
    sweep = (a0 - a1) if clockwise else (a1 - a0)
    sweep %= 2.0 * math.pi
    if sweep <= 1e-12:
        sweep = 2.0 * math.pi
    return sweep


def centre_unsigned(s1: float, s2: float, e1: float, e2: float, o1: float, o2: float, clockwise: bool,
                    tol: float, col: int, show) -> tuple[float, float]:
    """Seed §3.3.4: I/J are magnitudes; try the four signs, keep the centre equidistant from start and end.

    When more than one fits, the arc with the smaller sweep wins (then the smaller radius error).
    """
    o1, o2 = abs(o1), abs(o2)
    seen = set()
    fits = []
    for g1 in (1.0, -1.0):
        for g2 in (1.0, -1.0):
            c1, c2 = s1 + g1 * o1, s2 + g2 * o2
            if (c1, c2) in seen:
                continue
            seen.add((c1, c2))
            try:
                check_ijk(s1, s2, e1, e2, c1, c2, tol, col, show)
            except BlockError:
                continue
            err = abs(math.hypot(c1 - s1, c2 - s2) - math.hypot(c1 - e1, c2 - e2))
            fits.append((sweep_rad(s1, s2, e1, e2, c1, c2, clockwise), err, c1, c2))
    if not fits:
        raise BlockError("E023", col, "no choice of signs for the unsigned I and J puts the arc centre at the "
                                      f"same distance from the start and the end (offsets {show(o1)}, {show(o2)})")
    fits.sort()
    return fits[0][2], fits[0][3]

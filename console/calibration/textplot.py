"""Character plots for the terminal: several series on one grid, linear or log x axis."""

from __future__ import annotations

import math
from typing import Sequence

MARKS = "*o+x#"


def plot_lines(xs: Sequence[float], series: dict[str, Sequence[float]], *, width: int = 60,
               height: int = 12, log_x: bool = False, x_label: str = "", y_label: str = "") -> list[str]:
    """Render the series (name -> y values at xs) as text lines; the legend names each mark."""
    x = [math.log10(v) if log_x else float(v) for v in xs]
    ys = [float(v) for vals in series.values() for v in vals if math.isfinite(v)]
    if not x or not ys:
        return ["(no data)"]
    x_lo, x_hi = min(x), max(x)
    y_lo, y_hi = min(ys), max(ys)
    if y_hi - y_lo < 1e-12:
        y_lo, y_hi = y_lo - 1.0, y_hi + 1.0
    if x_hi - x_lo < 1e-12:
        x_hi = x_lo + 1.0
    grid = [[" "] * width for _ in range(height)]
    # the first series is drawn last so it stays on top where curves overlap
    for mark, values in reversed(list(zip(MARKS, series.values()))):
        for xv, yv in zip(x, values):
            if not math.isfinite(yv):
                continue
            col = round((xv - x_lo) / (x_hi - x_lo) * (width - 1))
            row = height - 1 - round((yv - y_lo) / (y_hi - y_lo) * (height - 1))
            grid[row][col] = mark
    lines = []
    for i, row in enumerate(grid):
        label = _fmt(y_hi) if i == 0 else _fmt(y_lo) if i == height - 1 else ""
        lines.append(f"{label:>10} |" + "".join(row))
    lines.append(" " * 11 + "+" + "-" * width)
    left = _fmt(10 ** x_lo if log_x else x_lo)
    right = _fmt(10 ** x_hi if log_x else x_hi)
    lines.append(" " * 12 + left + " " * max(1, width - len(left) - len(right)) + right)
    legend = "  ".join(f"{m} {name}" for m, name in zip(MARKS, series))
    head = f"{y_label}  vs  {x_label}{' (log)' if log_x else ''}".strip()
    return [head, legend] + lines


def _fmt(value: float) -> str:
    return f"{value:.4g}"


def polar_plot(series: dict[str, tuple[Sequence[float], Sequence[float]]], *, width: int = 61, height: int = 25,
               unit: str = "") -> list[str]:
    """Radial deviation about a circle, magnified: name -> (theta rad, deviation); a ballbar's polar plot.

    The reference circle (deviation 0) is drawn with dots at half the plot's
    radius; the band of +-scale fills the rest. A terminal cell is about twice
    as tall as wide, so x is stretched by two.
    """
    devs = [abs(float(v)) for _, dr in series.values() for v in dr if math.isfinite(v)]
    if not devs:
        return ["(no data)"]
    scale = max(devs) or 1.0
    grid = [[" "] * width for _ in range(height)]
    cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
    ry = cy                                # plot radius in rows
    for k in range(360):
        a = math.radians(k)
        _put(grid, cx + 2.0 * 0.5 * ry * math.cos(a), cy - 0.5 * ry * math.sin(a), ".")
    for mark, (theta, dr) in reversed(list(zip(MARKS, series.values()))):
        for a, d in zip(theta, dr):
            rho = ry * (0.5 + 0.5 * float(d) / scale)
            _put(grid, cx + 2.0 * rho * math.cos(a), cy - rho * math.sin(a), mark)
    legend = "  ".join(f"{m} {name}" for m, name in zip(MARKS, series))
    head = f"radial deviation, {_fmt(scale)} {unit} from the dotted circle to the edge".strip()
    return [head, legend + "  . nominal"] + ["".join(row).rstrip() for row in grid]


def _put(grid, x: float, y: float, mark: str) -> None:
    col, row = round(x), round(y)
    if 0 <= row < len(grid) and 0 <= col < len(grid[0]):
        grid[row][col] = mark

"""Live plot of following error per axis and contour error over the last seconds, with the FERROR limit."""

from __future__ import annotations

import numpy as np
from rich.text import Text

from console.ui.canvas import BrailleCanvas
from console.ui.widgets.canvas_widget import CanvasWidget

AXIS_STYLES = ("red", "green", "dodger_blue1")
CONTOUR_STYLE = "yellow"
LIMIT_STYLE = "magenta"


def contour_error(trace: np.ndarray) -> np.ndarray:
    """Following error perpendicular to the reference velocity (the contour error of a line)."""
    if len(trace) < 3:
        return np.zeros(len(trace))
    ref = np.ascontiguousarray(trace["ref"]).T          # (3, n): a trace row's fields are strided; copy once
    err = np.ascontiguousarray(trace["ferr"]).T
    vel = np.gradient(ref, axis=1)
    speed2 = np.einsum("ij,ij->j", vel, vel)
    along = np.divide(np.einsum("ij,ij->j", err, vel), speed2, out=np.zeros(len(trace)), where=speed2 > 0)
    perp = err - along * vel
    return np.sqrt(np.einsum("ij,ij->j", perp, perp))


class FerrorPlot(CanvasWidget):
    """Redrawn from the engine's trace buffer whenever a new trace arrives (>= 10 Hz)."""

    def __init__(self, ferror_limit: float, window_s: float = 5.0, **kwargs):
        super().__init__(**kwargs)
        self.limit = ferror_limit
        self.window_s = window_s
        self._trace = np.zeros(0)

    def show(self, trace: np.ndarray) -> None:
        """Repaint only when the picture changed: a machine at rest scrolls zeros, which look the same."""
        self._trace = trace
        self.update_picture()

    def build(self) -> tuple[Text, list]:
        width, height = self.size.width, max(self.size.height - 1, 1)
        canvas = BrailleCanvas(width, height)
        tr = self._trace
        scale = self.limit * 1.1
        peak = 0.0
        if len(tr) >= 2:
            t = tr["t"] - tr["t"][-1] + self.window_s
            keep = t >= 0
            tr, t = tr[keep], t[keep]
            series = [tr["ferr"][:, i] for i in range(3)] + [contour_error(tr)]
            peak = float(max(np.max(np.abs(s)) for s in series)) if len(tr) else 0.0
            scale = max(scale, peak * 1.1)
            dx = t / self.window_s * (canvas.dots_x - 1)
            mid = (canvas.dots_y - 1) / 2
            for s, style in zip(series, AXIS_STYLES + (CONTOUR_STYLE,)):
                canvas.series(dx, mid - s / scale * mid, style)
        mid = (canvas.dots_y - 1) / 2
        for sign in (1, -1):  # the trip limit, dotted
            y = mid - sign * self.limit / scale * mid
            xs = np.arange(0, canvas.dots_x, 3)
            canvas.points(xs, np.full(xs.size, round(y)), LIMIT_STYLE)
        out = Text(no_wrap=True, overflow="crop")
        out.append("ferr ", "bold")
        for axis, style in zip("XYZ", AXIS_STYLES):
            out.append(axis, style)
        out.append(" contour", CONTOUR_STYLE)
        out.append(f" lim \u00b1{self.limit:g}", LIMIT_STYLE)
        out.append(f" pk {peak:.4f}", "dim")
        return out, canvas.rows()

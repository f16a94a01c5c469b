"""Live plot of following error per axis and contour error over the last seconds, with the FERROR limit."""

from __future__ import annotations

import numpy as np
from rich.text import Text

from console.ui.canvas import BrailleCanvas
from console.ui.widgets.canvas_widget import CanvasWidget

AXIS_STYLES = ("red", "green", "dodger_blue1")
CONTOUR_STYLE = "yellow"
LIMIT_STYLE = "magenta"


def contour_error(trace: np.ndarray, err: np.ndarray | None = None) -> np.ndarray:
    """Following error perpendicular to the reference velocity (the contour error of a line).

    err: the trace's following error as a (3, n) array when the caller made it already."""
    if len(trace) < 3:
        return np.zeros(len(trace))
    ref = np.ascontiguousarray(trace["ref"]).T          # (3, n): a trace row's fields are strided; copy once
    err = np.ascontiguousarray(trace["ferr"]).T if err is None else err
    vel = np.gradient(ref, axis=1)
    speed2 = np.einsum("ij,ij->j", vel, vel)
    along = np.divide(np.einsum("ij,ij->j", err, vel), speed2, out=np.zeros(len(trace)), where=speed2 > 0)
    perp = err - along * vel
    return np.sqrt(np.einsum("ij,ij->j", perp, perp))


class FerrorPlot(CanvasWidget):
    """Redrawn from the engine's trace buffer whenever a new trace arrives (link.TRACE_HZ, 8 Hz)."""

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
            first = int(np.searchsorted(t, 0.0))           # the trace is in time order: a view, no copy
            tr, t = tr[first:], t[first:]
            err = np.ascontiguousarray(tr["ferr"]).T         # (3, n)
            series = np.vstack([err, contour_error(tr, err)])
            peak = float(np.abs(series).max()) if series.size else 0.0
            scale = max(scale, peak * 1.1)
            dx = t / self.window_s * (canvas.dots_x - 1)
            mid = (canvas.dots_y - 1) / 2
            canvas.series(dx, mid - series / scale * mid, AXIS_STYLES + (CONTOUR_STYLE,))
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

"""Toolpath preview: XY/XZ/YZ (V cycles), feeds and rapids, extents, soft limits, tool and backplot."""

from __future__ import annotations

import time

import numpy as np
from rich.text import Text

from console.ui.canvas import BrailleCanvas
from console.ui.widgets.canvas_widget import CanvasWidget
from console.ui.toolpath_geometry import VIEWS, Toolpath, project

_FEED, _RAPID, _BACK, _TOOL, _LIMIT, _EXTENT = "green", "grey50", "cyan", "bold red", "magenta", "blue"
# predicted contour error classes: within half the tolerance, within it, over it
_PRED = (("green", 0.0), ("yellow", 0.5), ("red", 1.0))
BACKPLOT_POINTS = 20_000
PREVIEW_PERIOD_S = 0.1


class ToolpathView(CanvasWidget):
    """Scaled to the program (the machine travel without one); static layers cached; <= 10 redraws a second."""

    def __init__(self, soft_min, soft_max, **kwargs):
        super().__init__(**kwargs)
        self.soft_min = np.array(soft_min, float)
        self.soft_max = np.array(soft_max, float)
        self.view = "XY"
        self.toolpath: Toolpath | None = None
        self.prediction = None            # console.ui.prediction.Prediction: colours the feed path
        self.tool = np.zeros(3)
        self._back = np.zeros((0, 3))
        self._static_key = None
        self._static: list = []
        self._last_refresh_s = 0.0

    def set_toolpath(self, toolpath: Toolpath | None) -> None:
        self.toolpath = toolpath
        self.clear_backplot()

    def set_prediction(self, prediction) -> None:
        self.prediction = prediction if prediction is not None and len(prediction.points) else None
        self.update_picture(force=True)

    def clear_backplot(self) -> None:
        self._back = np.zeros((0, 3))
        self.update_picture(force=True)

    def cycle_view(self) -> str:
        names = list(VIEWS)
        self.view = names[(names.index(self.view) + 1) % len(names)]
        self.update_picture(force=True)
        return self.view

    def move_tool(self, pos, trail: bool, force: bool = False) -> None:
        pos = np.array(pos, float)
        if trail and (len(self._back) == 0 or np.any(self._back[-1] != pos)):
            self._back = np.vstack([self._back[-(BACKPLOT_POINTS - 1):], pos])
        if np.any(pos != self.tool):
            self.tool = pos
            now = time.monotonic()
            if force or now - self._last_refresh_s >= PREVIEW_PERIOD_S:  # the preview need not follow at DRO rate
                self._last_refresh_s = now
                self.update_picture()

    def build(self) -> tuple[Text, list]:
        width, height = self.size.width, max(self.size.height - 1, 1)
        canvas = BrailleCanvas(width, height)
        h, v = VIEWS[self.view]
        to_dots = self._transform(canvas, h, v)
        key = (self.view, width, height, id(self.toolpath), id(self.prediction))
        if self._static_key != key:   # the path, extents and limits only change with view, size, program
            self._static = self._static_layers(width, height, to_dots, h, v)
            self._static_key = key
        for mask, style in self._static:
            canvas.add_mask(mask, style)
        if len(self._back):
            canvas.polyline(*to_dots(*project(self._back, self.view)), _BACK)
        tx, ty = to_dots(self.tool[h], self.tool[v])
        canvas.points(np.rint([tx - 1, tx, tx + 1, tx, tx]), np.rint([ty, ty, ty, ty - 1, ty + 1]), _TOOL)
        out = Text(no_wrap=True, overflow="crop")
        out.append(f"{self.view} (V) ", "bold")
        out.append("feed", _FEED)
        out.append(" rapid", _RAPID)
        out.append(" back", _BACK)
        out.append(" tool", _TOOL)
        out.append(" limits", _LIMIT)
        if self.prediction is not None:
            out.append(" err<\u00bdtol", "green")
            out.append(" <tol", "yellow")
            out.append(" >tol", "red")
        if self.toolpath and self.toolpath.decimated:
            out.append(" decimated", "dim")
        if not (0 <= tx < canvas.dots_x and 0 <= ty < canvas.dots_y):
            out.append(" tool off view", "bold red")
        return out, canvas.rows()

    def _transform(self, canvas, h, v):
        """Machine (h, v) -> dots, scaled to the toolpath (the soft-limit box when no program)."""
        tp = self.toolpath
        if tp:
            lo, hi = np.array(tp.extents_min), np.array(tp.extents_max)
        else:  # no program: the machine's travel, so the view (and its cache) stays put as the tool moves
            lo, hi = self.soft_min, self.soft_max
        span = max(hi[h] - lo[h], hi[v] - lo[v], 1e-3) * 1.1
        scale = min((canvas.dots_x - 1) / span, (canvas.dots_y - 1) / span)
        cx, cy = (lo[h] + hi[h]) / 2, (lo[v] + hi[v]) / 2
        mx, my = (canvas.dots_x - 1) / 2, (canvas.dots_y - 1) / 2

        def to_dots(a, b):
            return (np.asarray(a) - cx) * scale + mx, my - (np.asarray(b) - cy) * scale
        return to_dots

    def _static_layers(self, width, height, to_dots, h, v) -> list:
        canvas = BrailleCanvas(width, height)
        styles = []
        self._limits(canvas, to_dots, h, v)
        styles += [_LIMIT] * 4
        tp = self.toolpath
        if tp:
            emin, emax = np.array(tp.extents_min), np.array(tp.extents_max)
            box = np.array([[emin[h], emin[v]], [emax[h], emin[v]], [emax[h], emax[v]],
                            [emin[h], emax[v]], [emin[h], emin[v]]])
            canvas.polyline(*to_dots(box[:, 0], box[:, 1]), _EXTENT)
            canvas.polyline(*to_dots(*project(tp.rapid, self.view)), _RAPID)
            styles += [_EXTENT, _RAPID]
            if self.prediction is None:
                canvas.polyline(*to_dots(*project(tp.feed, self.view)), _FEED)
                styles.append(_FEED)
            else:
                styles += self._prediction_layer(canvas, to_dots)
        return [(canvas.mask_of(i), style) for i, style in enumerate(styles)]

    def _prediction_layer(self, canvas, to_dots) -> list[str]:
        """The simulated table path, each point in the colour of its predicted contour error."""
        pred = self.prediction
        ratio = pred.errors / pred.tolerance
        styles = []
        for k, (style, low) in enumerate(_PRED):
            high = _PRED[k + 1][1] if k + 1 < len(_PRED) else np.inf
            pick = (ratio >= low) & (ratio < high) if k else ratio < high
            xs, ys = to_dots(*project(pred.points[pick], self.view))
            canvas.points(np.rint(xs), np.rint(ys), style)
            styles.append(style)
        return styles

    def _limits(self, canvas, to_dots, h, v) -> None:
        big = 1e6
        for axis_value, horizontal in ((self.soft_min[h], True), (self.soft_max[h], True),
                                       (self.soft_min[v], False), (self.soft_max[v], False)):
            if horizontal:
                xs, ys = to_dots([axis_value, axis_value], [-big, big])
            else:
                xs, ys = to_dots([-big, big], [axis_value, axis_value])
            xs, ys = np.clip(xs, -5, canvas.dots_x + 5), np.clip(ys, -5, canvas.dots_y + 5)
            canvas.polyline(xs, ys, _LIMIT)

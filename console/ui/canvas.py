"""Braille-dot canvas: numpy point sets rasterised into coloured terminal cells (2x4 dots a cell)."""

from __future__ import annotations

import numpy as np
from rich.text import Text

# Bit of each dot in a braille cell, indexed [row 0..3][col 0..1] (Unicode U+2800 block).
_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint8)


class BrailleCanvas:
    """Layers of dots; each cell takes the colour of the highest layer that set a dot in it."""

    def __init__(self, width_cells: int, height_cells: int):
        self.width = max(1, width_cells)
        self.height = max(1, height_cells)
        self._layers: list[tuple[np.ndarray, str]] = []
        self._labels: list[tuple[int, int, str, str]] = []

    @property
    def dots_x(self) -> int:
        return self.width * 2

    @property
    def dots_y(self) -> int:
        return self.height * 4

    def points(self, dx: np.ndarray, dy: np.ndarray, style: str) -> None:
        """Add a layer of dots at dot coordinates (x right, y down); points off the canvas are dropped."""
        mask = np.zeros((self.height, self.width), dtype=np.uint8)
        dx = np.asarray(dx, dtype=np.int64)
        dy = np.asarray(dy, dtype=np.int64)
        keep = (dx >= 0) & (dx < self.dots_x) & (dy >= 0) & (dy < self.dots_y)
        dx, dy = dx[keep], dy[keep]
        if dx.size:
            np.bitwise_or.at(mask, (dy // 4, dx // 2), _BITS[dy % 4, dx % 2])
        self._layers.append((mask, style))

    def add_mask(self, mask: np.ndarray, style: str) -> None:
        """Add a layer rasterised earlier (a cached `mask_of`)."""
        self._layers.append((mask, style))

    def mask_of(self, index: int) -> np.ndarray:
        return self._layers[index][0]

    def polyline(self, dx: np.ndarray, dy: np.ndarray, style: str, max_dots: int = 200_000) -> None:
        """Add a layer with straight segments joining consecutive points (NaN breaks the line)."""
        self.points(*segment_dots(np.asarray(dx, float), np.asarray(dy, float), max_dots,
                                  bounds=(self.dots_x, self.dots_y)), style)

    def series(self, dx: np.ndarray, dy: np.ndarray, styles) -> None:
        """Time series on one time axis (dx not decreasing, no NaN; dy (n,) or (k, n), one style each) as
        polylines: more points than dot columns are first reduced to each column's first, lowest, highest
        and last point, which draw the same dots."""
        dx, dy = np.asarray(dx, float), np.atleast_2d(np.asarray(dy, float))
        styles = [styles] if isinstance(styles, str) else styles
        if dx.size > 4 * self.dots_x:
            dx, dy = column_envelope(dx, dy)
        for row, style in zip(dy, styles):
            self.polyline(dx, row, style)

    def label(self, row: int, col: int, text: str, style: str = "") -> None:
        self._labels.append((row, col, text, style))

    def render(self) -> Text:
        out = Text(no_wrap=True, overflow="crop")
        for r, runs in enumerate(self.rows()):
            for text, style in runs:
                out.append(text, style or None)
            if r < self.height - 1:
                out.append("\n")
        return out

    def rows(self) -> list[tuple[tuple[str, str], ...]]:
        """Each row as runs of (text, style): cheap to compare, cheap to turn into strips."""
        bits = np.zeros((self.height, self.width), dtype=np.uint8)
        owner = np.full((self.height, self.width), -1, dtype=np.int16)
        for index, (mask, _style) in enumerate(self._layers):
            bits |= mask
            owner[mask != 0] = index
        codes = np.where(bits != 0, 0x2800 + bits.astype(np.int32), 32)
        styles = [style for _mask, style in self._layers]
        chars = [list(map(chr, row)) for row in codes.tolist()]
        owners = owner.tolist()
        for row, col, text, style in self._labels:   # labels overwrite dots
            if 0 <= row < self.height:
                for i, ch in enumerate(text):
                    if 0 <= col + i < self.width:
                        chars[row][col + i] = ch
                        owners[row][col + i] = -2 - len(styles)
                        styles.append(style)
        out = []
        for r in range(self.height):
            runs, start, row_owner = [], 0, owners[r]
            for i in range(1, self.width + 1):
                if i == self.width or row_owner[i] != row_owner[start]:
                    o = row_owner[start]
                    style = styles[o] if o >= 0 else (styles[-2 - o] if o <= -2 else "")
                    runs.append(("".join(chars[r][start:i]), style))
                    start = i
            out.append(tuple(runs))
        return out


def segment_dots(dx: np.ndarray, dy: np.ndarray, max_dots: int,
                 bounds: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Dot coordinates along the segments of a polyline, about one dot apart (vectorised).

    bounds: (width, height) in dots; segments wholly to one side of the canvas are dropped first.
    """
    if dx.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    if dx.size == 1:
        return np.rint(dx).astype(np.int64), np.rint(dy).astype(np.int64)
    x0, y0, x1, y1 = dx[:-1], dy[:-1], dx[1:], dy[1:]
    ok = np.isfinite(x0) & np.isfinite(y0) & np.isfinite(x1) & np.isfinite(y1)
    if bounds is not None:
        w, h = bounds
        ok &= ~((x0 < 0) & (x1 < 0)) & ~((x0 >= w) & (x1 >= w)) & ~((y0 < 0) & (y1 < 0)) & \
            ~((y0 >= h) & (y1 >= h))
    x0, y0, x1, y1 = x0[ok], y0[ok], x1[ok], y1[ok]
    if x0.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    steps = np.ceil(np.maximum(np.abs(x1 - x0), np.abs(y1 - y0))).astype(np.int64) + 1
    steps = np.minimum(steps, 4096)  # a segment far off-canvas must not explode the count
    total = int(steps.sum())
    if total > max_dots:  # decimate: fewer dots per segment, keep the ends
        steps = np.maximum(2, (steps * max_dots) // max(total, 1))
        total = int(steps.sum())
    seg = np.repeat(np.arange(steps.size), steps)
    first = np.cumsum(steps) - steps
    frac = (np.arange(total) - first[seg]) / np.maximum(steps[seg] - 1, 1)
    px = x0[seg] + (x1[seg] - x0[seg]) * frac
    py = y0[seg] + (y1[seg] - y0[seg]) * frac
    return np.rint(px).astype(np.int64), np.rint(py).astype(np.int64)


def column_envelope(dx: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per dot column (dx rounded), the points first, min, max, last in that order: a dense series's picture
    from four points a column (1 kHz x 5 s = 5000 samples into a 50-dot-wide plot cost ~50 ms a redraw)."""
    col = np.rint(dx)
    starts = np.flatnonzero(np.r_[True, col[1:] != col[:-1]])
    ends = np.r_[starts[1:], col.size] - 1
    lo, hi = np.minimum.reduceat(dy, starts, axis=-1), np.maximum.reduceat(dy, starts, axis=-1)
    xs = np.stack([dx[starts], col[starts], col[starts], dx[ends]], axis=-1).ravel()
    ys = np.stack([dy[..., starts], lo, hi, dy[..., ends]], axis=-1).reshape(*dy.shape[:-1], -1)
    return xs, ys

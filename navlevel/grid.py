"""A uniform grid over axis-aligned rectangles, so that the per-tick geometry looks at what is near.

The simulation asks, every tick or so, how far the robot is from the nearest wall, which wall
boxes its swept disc may touch, which area holds it, and which walls explain an echo. Over every
wall and every area of the map those questions cost time in proportion to the building; over
the rectangles of the few grid cells around the robot they cost the same in any building.
Every answer is exact: the candidates a query returns include every rectangle that overlaps
the query's rectangle (and perhaps a few more), so a minimum or a test computed over them is
the one computed over all.

>>> g = RectGrid([(0, 0, 1, 1), (5, 5, 6, 6), (0.5, 0.5, 9, 0.6)], cell=2.0)
>>> g.near(0, 0, 1, 1).tolist()
[0, 2]
>>> g.near(5.5, 5.5, 5.6, 5.6).tolist()
[1]
>>> g.nearest_distance(5.5, 4.0)
1.0
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["RectGrid"]

_MEMO = 4096  # cell ranges whose answers are kept
_amin = np.minimum.reduce
_ZERO = np.array(0.0)  # an array operand costs numpy about half what a Python float does


class RectGrid:
    """Rectangles (xmin, ymin, xmax, ymax) bucketed by the square cells of side ``cell`` they overlap.

    Parameters
    ----------
    rects : sequence of 4-tuples or an (n, 4) array
        The rectangles; a query answers indices into it.
    cell : float
        The cells' side (metres).
    grow : float
        Each rectangle is bucketed as if grown by this much on every side (e.g. a tolerance
        that a containment test allows).
    """

    def __init__(self, rects, *, cell: float = 4.0, grow: float = 0.0):
        self.rects = np.asarray(rects, dtype=float).reshape(-1, 4)
        self.cell = float(cell)
        self._cells: dict[tuple[int, int], list[int]] = {}
        self._point = np.zeros((4, 1))  # see _distance
        self._none = (np.zeros(0, dtype=int), self.rects[:0], _signed(self.rects[:0]))
        if not len(self.rects):
            self._lo = (0, 0)
            return
        r = self.rects
        ix0 = np.floor((r[:, 0] - grow) / cell).astype(int)
        iy0 = np.floor((r[:, 1] - grow) / cell).astype(int)
        ix1 = np.floor((r[:, 2] + grow) / cell).astype(int)
        iy1 = np.floor((r[:, 3] + grow) / cell).astype(int)
        cells = self._cells
        for i, (a, b, c, d) in enumerate(zip(ix0.tolist(), iy0.tolist(), ix1.tolist(), iy1.tolist())):
            for gx in range(a, c + 1):
                for gy in range(b, d + 1):
                    cells.setdefault((gx, gy), []).append(i)
        self._arrays = {k: np.array(v) for k, v in cells.items()}
        self._memo: dict[tuple[int, int, int, int], np.ndarray] = {}  # cell range -> its candidates
        self._span = (int(ix0.min()), int(iy0.min()), int(ix1.max()), int(iy1.max()))

    def __len__(self) -> int:
        return len(self.rects)

    def near(self, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
        """The indices (sorted, unique) of the rectangles bucketed in the cells the query rectangle
        overlaps (do not modify: the answer for a range of cells is kept, the robot asks again)."""
        return self._near(x0, y0, x1, y1)[0]

    def boxes_near(self, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
        """The rectangles themselves of :meth:`near`, (k, 4) (do not modify)."""
        return self._near(x0, y0, x1, y1)[1]

    def _near(self, x0, y0, x1, y1):
        if not self._cells:
            return self._none
        c = self.cell
        sx0, sy0, sx1, sy1 = self._span
        gx0, gy0 = max(math.floor(x0 / c), sx0), max(math.floor(y0 / c), sy0)
        gx1, gy1 = min(math.floor(x1 / c), sx1), min(math.floor(y1 / c), sy1)
        key = (gx0, gy0, gx1, gy1)
        found = self._memo.get(key)
        if found is None:
            if len(self._memo) >= _MEMO:  # bounded: a long run over a big building
                self._memo.clear()
            ix = self._gather(gx0, gy0, gx1, gy1)
            boxes = self.rects[ix]
            ix.flags.writeable = boxes.flags.writeable = False  # kept: shared by every caller
            found = self._memo[key] = (ix, boxes, _signed(boxes))
        return found

    def _gather(self, gx0: int, gy0: int, gx1: int, gy1: int) -> np.ndarray:
        arrays = self._arrays
        found = [
            a for gx in range(gx0, gx1 + 1) for gy in range(gy0, gy1 + 1) if (a := arrays.get((gx, gy))) is not None
        ]
        if not found:
            return np.zeros(0, dtype=int)
        if len(found) == 1:
            return found[0]
        return np.unique(np.concatenate(found))

    def around(self, x: float, y: float, reach: float) -> np.ndarray:
        """The candidate rectangles within ``reach`` of the point (see :meth:`near`)."""
        return self.near(x - reach, y - reach, x + reach, y + reach)

    def nearest_distance(self, x: float, y: float, start: float | None = None) -> float:
        """The exact distance from the point to the nearest rectangle (``inf`` when there is none).

        Searches a square of half-side ``start`` (default: one cell) around the point, growing
        it fourfold until the nearest rectangle found lies within it: every rectangle nearer
        than the half-side overlaps the square, so the minimum is then the global one.
        """
        n = len(self.rects)
        if n == 0:
            return math.inf
        reach = self.cell if start is None else start
        while True:
            ix, _, signed = self._near(x - reach, y - reach, x + reach, y + reach)
            if len(ix) == n:  # everything: the plain minimum
                return self._distance(signed, x, y)
            if len(ix):
                d = self._distance(signed, x, y)
                if d <= reach:
                    return d
            reach *= 4.0

    def _distance(self, signed: np.ndarray, x: float, y: float) -> float:
        """The distance from the point to the nearest rectangle given as :func:`_signed` rows."""
        # rows: xmin - x, ymin - y, x - xmax, y - ymax (-xmax - -x is x - xmax, exactly)
        pt = self._point  # (x, y, -x, -y) as a column, written in place: no array made per call
        pt[0, 0], pt[1, 0], pt[2, 0], pt[3, 0] = x, y, -x, -y
        d = signed - pt
        d = np.maximum(d[:2], d[2:])  # the gaps along x and y (negative inside)
        np.maximum(d, _ZERO, out=d)
        d *= d
        return math.sqrt(_amin(d[0] + d[1]))


def _signed(boxes: np.ndarray) -> np.ndarray:
    """The rectangles as four rows xmin, ymin, -xmax, -ymax: a point's gaps to all of them in
    one subtraction (see :meth:`RectGrid._distance`)."""
    out = np.concatenate((boxes[:, :2], -boxes[:, 2:]), axis=1).T.copy()
    out.flags.writeable = False
    return out

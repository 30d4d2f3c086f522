"""002's mapping world, batched: B drones, each over its own map, as numpy arrays.

One `Drones` state serves both the single env (B = 1) and the vector env (B drones at once), so
the two cannot drift apart.

* Map: the sum of 4 axis-aligned Gaussian PDFs (means uniform in the 20 x 20 world, variances
  uniform in [3, 15]), min-max normalized over the dense point set X, then mapped to [0.5, 1].
  A map is a function of its seed alone.
* X: a P x P grid of cell-centred points (P = points_per_cell * M), so every belief cell owns
  exactly points_per_cell^2 points.
* Belief: an M x M grid of (mean, variance), prior (0, 1); a visit sets its cell's mean to the
  measured value and its variance to 0. Read at X piecewise-constantly: a point takes its cell's mean.
* Map error L = ||B(theta, X) - y||_2, kept per cell as the sum of squared errors, so a visit
  updates one cell in O(1): n m^2 - 2 m S1 + S2 with S1, S2 the cell's sums of y and y^2.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

WORLD = 20.0
N_GAUSSIANS = 4
VARIANCE_RANGE = (3.0, 15.0)
VALUE_RANGE = (0.5, 1.0)


@dataclass(frozen=True)
class Geometry:
    cells: int = 7  # M: belief (and observation) grid per side
    points_per_cell: int = 10  # X has (cells * points_per_cell)^2 points

    @property
    def points(self) -> int:
        return self.cells * self.points_per_cell

    def axis(self) -> np.ndarray:
        """X's coordinates along one axis (cell-centred)."""
        return (np.arange(self.points) + 0.5) * (WORLD / self.points)

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """(B, 2) world (x, y) -> (B, 2) belief cell (row, column)."""
        index = np.floor(xy / (WORLD / self.cells)).astype(np.int64)
        return np.clip(index[:, ::-1], 0, self.cells - 1)


def mixture_parameters(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A map's Gaussian means (4, 2) and axis variances (4, 2), from its seed alone."""
    rng = np.random.default_rng(seed)
    return rng.uniform(0.0, WORLD, (N_GAUSSIANS, 2)), rng.uniform(*VARIANCE_RANGE, (N_GAUSSIANS, 2))


def _pdf_1d(coords: np.ndarray, mean: np.ndarray, var: np.ndarray) -> np.ndarray:
    """(..., G, K) normal densities of K coordinates under G one-dimensional Gaussians."""
    return np.exp(-0.5 * (coords - mean[..., None]) ** 2 / var[..., None]) / np.sqrt(2 * np.pi * var[..., None])


def raw_density(means: np.ndarray, variances: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The unnormalized mixture at points (x_k, y_k): means, variances (B, G, 2); x, y (B, K) -> (B, K)."""
    gx = _pdf_1d(x[:, None, :], means[..., 0], variances[..., 0])
    gy = _pdf_1d(y[:, None, :], means[..., 1], variances[..., 1])
    return (gx * gy).sum(axis=1)


class Drones:
    """The state of B drone-mapping episodes; every method is vectorized over the B rows."""

    def __init__(self, n: int, geometry: Geometry = Geometry(), measurement_noise: float = 0.0):
        self.n, self.geometry, self.noise = n, geometry, measurement_noise
        m = geometry.cells
        self.mean = np.zeros((n, m, m))
        self.var = np.ones((n, m, m))
        self.error_sq = np.zeros((n, m, m))  # per cell: sum over its points of (belief - y)^2
        self.sum_y = np.zeros((n, m, m))
        self.sum_y2 = np.zeros((n, m, m))
        self.means = np.zeros((n, N_GAUSSIANS, 2))
        self.variances = np.ones((n, N_GAUSSIANS, 2))
        self.lo, self.hi = np.zeros(n), np.ones(n)  # raw density's min and max over X
        self.position = np.zeros((n, 2), dtype=np.int64)  # the drone's belief cell (row, column)
        self.truth = np.zeros((n, geometry.points, geometry.points))  # y on X

    # -- maps -------------------------------------------------------------------------------
    def load_maps(self, rows: np.ndarray, seeds: Sequence[int]) -> None:
        """Generate the maps of ``seeds`` into ``rows`` and reset their beliefs to the prior."""
        g = self.geometry
        params = [mixture_parameters(int(s)) for s in seeds]
        means, variances = np.stack([p[0] for p in params]), np.stack([p[1] for p in params])
        axis = np.broadcast_to(g.axis(), (len(rows), g.points))
        gx = _pdf_1d(axis[:, None, :], means[..., 0], variances[..., 0])  # (B, G, P), separable
        gy = _pdf_1d(axis[:, None, :], means[..., 1], variances[..., 1])
        raw = np.einsum("bgi,bgj->bij", gy, gx)  # rows are y, columns are x
        lo, hi = raw.min(axis=(1, 2)), raw.max(axis=(1, 2))
        truth = self._scale(raw, lo[:, None, None], hi[:, None, None])
        blocks = truth.reshape(len(rows), g.cells, g.points_per_cell, g.cells, g.points_per_cell)
        self.means[rows], self.variances[rows], self.lo[rows], self.hi[rows] = means, variances, lo, hi
        self.truth[rows] = truth
        self.sum_y[rows] = blocks.sum(axis=(2, 4))
        self.sum_y2[rows] = (blocks**2).sum(axis=(2, 4))
        self.mean[rows], self.var[rows] = 0.0, 1.0
        self.error_sq[rows] = self.sum_y2[rows]

    @staticmethod
    def _scale(raw, lo, hi):
        low, high = VALUE_RANGE
        return low + (high - low) * (raw - lo) / (hi - lo)

    # -- the task ---------------------------------------------------------------------------
    def map_error(self) -> np.ndarray:
        return np.sqrt(self.error_sq.sum(axis=(1, 2)))

    def visit(self, xy: np.ndarray, noise: np.ndarray | None = None, rows: np.ndarray | None = None) -> np.ndarray:
        """Fly drones ``rows`` (default all) to world points xy (len(rows), 2) and measure; returns
        their rewards R_t = L_{t-1} - L_t (002 eq. 3-4)."""
        rows = np.arange(self.n) if rows is None else rows
        before = np.sqrt(self.error_sq[rows].sum(axis=(1, 2)))
        raw = raw_density(self.means[rows], self.variances[rows], xy[:, :1], xy[:, 1:])[:, 0]
        value = np.clip(self._scale(raw, self.lo[rows], self.hi[rows]), *VALUE_RANGE)
        if noise is not None:
            value = value + noise
        cell = self.geometry.cell_of(xy)
        r, c = cell[:, 0], cell[:, 1]
        n_points = self.geometry.points_per_cell**2
        self.mean[rows, r, c], self.var[rows, r, c] = value, 0.0
        self.error_sq[rows, r, c] = n_points * value**2 - 2 * value * self.sum_y[rows, r, c] + self.sum_y2[rows, r, c]
        self.position[rows] = cell
        return before - np.sqrt(self.error_sq[rows].sum(axis=(1, 2)))

    def observe(self, centered: bool = False) -> np.ndarray:
        """(B, 2, M, M) float32: mean and variance scaled to [-1, 1] (2v - 1) and clipped. Centered:
        the grid shifted so the drone's cell is at the middle, cells off the world shown as known zeros."""
        obs = np.clip(np.stack([self.mean, self.var], axis=1) * 2.0 - 1.0, -1.0, 1.0).astype(np.float32)
        if not centered:
            return obs
        m, half = self.geometry.cells, self.geometry.cells // 2
        padded = np.full((self.n, 2, 3 * m, 3 * m), -1.0, dtype=np.float32)
        padded[:, :, m:2 * m, m:2 * m] = obs
        out = np.empty_like(obs)
        for i, (r, c) in enumerate(self.position):
            out[i] = padded[i, :, m + r - half:m + r - half + m, m + c - half:m + c - half + m]
        return out

    def cell_centres(self, n_per_side: int) -> np.ndarray:
        """(n^2, 2) world (x, y) of an n x n action grid's cell centres, row-major."""
        centres = (np.arange(n_per_side) + 0.5) * (WORLD / n_per_side)
        rows, cols = np.meshgrid(centres, centres, indexing="ij")
        return np.stack([cols.ravel(), rows.ravel()], axis=1)

    def gains(self, xy: np.ndarray) -> np.ndarray:
        """(B, K): how much the map error of each drone would fall by visiting each of K points
        (noise-free); the perfect agent's look-ahead, using the ground truth."""
        value = self.value_at_many(xy)  # (B, K)
        cell = self.geometry.cell_of(xy)  # (K, 2)
        s1, s2 = self.sum_y[:, cell[:, 0], cell[:, 1]], self.sum_y2[:, cell[:, 0], cell[:, 1]]
        new = self.geometry.points_per_cell**2 * value**2 - 2 * value * s1 + s2
        total = self.error_sq.sum(axis=(1, 2))[:, None]
        old = self.error_sq[:, cell[:, 0], cell[:, 1]]
        return np.sqrt(total) - np.sqrt(np.maximum(total - old + new, 0.0))

    def value_at_many(self, xy: np.ndarray) -> np.ndarray:
        """(B, K) ground truth at the same K world points for every drone."""
        k = len(xy)
        raw = raw_density(self.means, self.variances, np.broadcast_to(xy[:, 0], (self.n, k)),
                          np.broadcast_to(xy[:, 1], (self.n, k)))
        return np.clip(self._scale(raw, self.lo[:, None], self.hi[:, None]), *VALUE_RANGE)

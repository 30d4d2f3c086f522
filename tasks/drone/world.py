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

from . import VARIANCE_RANGE  # the spec's (the package's __init__, already imported)

WORLD = 20.0
N_GAUSSIANS = 4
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


def _uniforms(seeds: np.ndarray, k: int) -> np.ndarray:
    """(B, k) uniforms in [0, 1), a fixed function of each seed (splitmix64 of seed * k + j):
    vectorized, so a batch of maps costs no Python loop."""
    with np.errstate(over="ignore"):
        z = seeds.astype(np.uint64)[:, None] * np.uint64(k) + np.arange(k, dtype=np.uint64)
        z = z + np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) / 2.0**53


def mixture_parameters(seeds, peak_variance: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The maps' Gaussian means (B, 4, 2) and axis variances (B, 4, 2), from their seeds alone; with
    ``peak_variance`` (a family of maps: an evaluation grid), every variance is that instead."""
    u = _uniforms(np.atleast_1d(np.asarray(seeds, dtype=np.int64)), 4 * N_GAUSSIANS).reshape(-1, 2, N_GAUSSIANS, 2)
    low, high = VARIANCE_RANGE
    variances = low + (high - low) * u[:, 1]
    return u[:, 0] * WORLD, variances if peak_variance is None else np.full_like(variances, peak_variance)


def map_context(context: dict) -> dict[str, float]:
    """A drone context: the map's seed, and on the map-families grid its peak variance."""
    if "map" not in context or not set(context) <= {"map", "peak_variance"}:
        raise ValueError(f"a drone-mapping context is {{'map': seed}} (and, on a grid, peak_variance); got {sorted(context)}")
    return {"map": float(int(context["map"])), **{k: float(context[k]) for k in ("peak_variance",) if k in context}}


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
        self.total_sq = np.zeros(n)  # their sum, kept incrementally
        self.sum_y = np.zeros((n, m, m))
        self.sum_y2 = np.zeros((n, m, m))
        self.means = np.zeros((n, N_GAUSSIANS, 2))
        self.variances = np.ones((n, N_GAUSSIANS, 2))
        self.lo, self.hi = np.zeros(n), np.ones(n)  # raw density's min and max over X
        self.position = np.zeros((n, 2), dtype=np.int64)  # the drone's belief cell (row, column)

    # -- maps -------------------------------------------------------------------------------
    def load_maps(self, rows: np.ndarray, seeds: Sequence[int], peak_variance: float | None = None) -> None:
        """Generate the maps of ``seeds`` (`mixture_parameters`) into ``rows`` and reset their beliefs to the prior."""
        g = self.geometry
        means, variances = mixture_parameters(seeds, peak_variance)
        axis = g.axis()
        gx = _pdf_1d(axis, means[..., 0], variances[..., 0])  # (B, G, P): the mixture is separable
        gy = _pdf_1d(axis, means[..., 1], variances[..., 1])
        raw = np.matmul(gy.transpose(0, 2, 1), gx)  # (B, P, P), rows are y, columns are x
        flat = raw.reshape(len(rows), -1)
        lo, hi = flat.min(axis=1), flat.max(axis=1)
        low, high = VALUE_RANGE
        b = (high - low) / (hi - lo)  # y = a + b raw
        a = low - b * lo
        blocks = self._block_sums()
        r1, r2 = blocks @ raw @ blocks.T, blocks @ (raw * raw) @ blocks.T  # per cell: sums of raw, raw^2
        n, a3, b3 = g.points_per_cell**2, a[:, None, None], b[:, None, None]
        self.means[rows], self.variances[rows], self.lo[rows], self.hi[rows] = means, variances, lo, hi
        self.sum_y[rows] = n * a3 + b3 * r1
        self.sum_y2[rows] = n * a3**2 + 2 * a3 * b3 * r1 + b3**2 * r2
        self.mean[rows], self.var[rows] = 0.0, 1.0
        self.error_sq[rows] = self.sum_y2[rows]
        self.total_sq[rows] = self.sum_y2[rows].sum(axis=(1, 2))

    def _block_sums(self) -> np.ndarray:
        """(M, P): row i sums the points of cell i along one axis."""
        g = self.geometry
        return np.kron(np.eye(g.cells), np.ones((1, g.points_per_cell)))

    def truth(self, row: int) -> np.ndarray:
        """y on X (P x P) for one drone's map: for tests and plots, not the hot path."""
        g = self.geometry
        axis = g.axis()
        raw = raw_density(self.means[row:row + 1], self.variances[row:row + 1],
                          np.tile(axis, g.points)[None], np.repeat(axis, g.points)[None])[0]
        return self._scale(raw, self.lo[row], self.hi[row]).reshape(g.points, g.points)

    @staticmethod
    def _scale(raw, lo, hi):
        low, high = VALUE_RANGE
        return low + (high - low) * (raw - lo) / (hi - lo)

    # -- the task ---------------------------------------------------------------------------
    def map_error(self) -> np.ndarray:
        return np.sqrt(self.total_sq)

    def visit(self, xy: np.ndarray, noise: np.ndarray | None = None, rows: np.ndarray | None = None) -> np.ndarray:
        """Fly drones ``rows`` (default all) to world points xy (len(rows), 2) and measure; returns
        their rewards R_t = L_{t-1} - L_t (002 eq. 3-4)."""
        rows = np.arange(self.n) if rows is None else rows
        before = np.sqrt(self.total_sq[rows])
        raw = raw_density(self.means[rows], self.variances[rows], xy[:, :1], xy[:, 1:])[:, 0]
        value = np.clip(self._scale(raw, self.lo[rows], self.hi[rows]), *VALUE_RANGE)
        if noise is not None:
            value = value + noise
        cell = self.geometry.cell_of(xy)
        r, c = cell[:, 0], cell[:, 1]
        n_points = self.geometry.points_per_cell**2
        self.mean[rows, r, c], self.var[rows, r, c] = value, 0.0
        error = n_points * value**2 - 2 * value * self.sum_y[rows, r, c] + self.sum_y2[rows, r, c]
        self.total_sq[rows] += error - self.error_sq[rows, r, c]
        self.error_sq[rows, r, c] = error
        self.position[rows] = cell
        return before - np.sqrt(self.total_sq[rows])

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
        total = self.total_sq[:, None]
        old = self.error_sq[:, cell[:, 0], cell[:, 1]]
        return np.sqrt(total) - np.sqrt(np.maximum(total - old + new, 0.0))

    def value_at_many(self, xy: np.ndarray) -> np.ndarray:
        """(B, K) ground truth at the same K world points for every drone."""
        k = len(xy)
        raw = raw_density(self.means, self.variances, np.broadcast_to(xy[:, 0], (self.n, k)),
                          np.broadcast_to(xy[:, 1], (self.n, k)))
        return np.clip(self._scale(raw, self.lo[:, None], self.hi[:, None]), *VALUE_RANGE)

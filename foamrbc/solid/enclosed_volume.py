"""The volume enclosed by a closed surface of quadrilaterals, with its gradient and Hessian.

Each quadrilateral counts as the mean of its two triangulations (along either diagonal), so the
measure does not depend on how a warped face is split. Each triangle (p, q, r) contributes the
signed tetrahedron p . (q x r) / 6 with the origin; for a closed surface the origin drops out.
The faces must be ordered so that their normals point out of the enclosed region.
"""

from __future__ import annotations

import numpy as np

# the four triangles of a quadrilateral (0 1 2 3): both diagonal splits, each weighted 1/2
_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3], [0, 1, 3], [1, 2, 3]])


def _skew(v: np.ndarray) -> np.ndarray:
    """(..., 3) -> (..., 3, 3) with skew(v) w = v x w."""
    s = np.zeros(v.shape + (3,))
    s[..., 0, 1], s[..., 0, 2] = -v[..., 2], v[..., 1]
    s[..., 1, 0], s[..., 1, 2] = v[..., 2], -v[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -v[..., 1], v[..., 0]
    return s


class EnclosedVolume:
    """V(x) of the surface ``quads`` (Q, 4) of node indices."""

    def __init__(self, quads: np.ndarray, n_nodes: int):
        self.quads = np.asarray(quads, dtype=np.int64)
        tri = self.quads[:, _TRIANGLES].reshape(-1, 3)  # (4Q, 3), weight 1/2 each
        self.triangles = tri
        self.n_dofs = 3 * n_nodes
        dofs = 3 * tri[:, :, None] + np.arange(3)  # (T, 3 nodes, 3)
        flat = dofs.reshape(len(tri), 9)
        self._dofs = flat
        self._rows = np.repeat(flat, 9, axis=1).ravel()
        self._cols = np.tile(flat, (1, 9)).ravel()

    def value(self, x: np.ndarray) -> float:
        p, q, r = (x[self.triangles[:, k]] for k in range(3))
        return float(0.5 * np.einsum("ti,ti->", p, np.cross(q, r)) / 6.0)

    def gradient(self, x: np.ndarray) -> np.ndarray:
        p, q, r = (x[self.triangles[:, k]] for k in range(3))
        g = np.stack([np.cross(q, r), np.cross(r, p), np.cross(p, q)], axis=1) * (0.5 / 6.0)
        return np.bincount(self._dofs.ravel(), weights=g.reshape(-1), minlength=self.n_dofs)

    def hessian(self, x: np.ndarray):
        """COO data (rows, cols, values) of d^2 V / dx^2."""
        p, q, r = (x[self.triangles[:, k]] for k in range(3))
        h = np.zeros((len(p), 3, 3, 3, 3))  # (T, node a, comp i, node b, comp j)
        c = 0.5 / 6.0
        # d/dq of (q x r) is -skew(r), etc.; the diagonal blocks vanish
        h[:, 0, :, 1, :] = -_skew(r) * c
        h[:, 0, :, 2, :] = _skew(q) * c
        h[:, 1, :, 2, :] = -_skew(p) * c
        h[:, 1, :, 0, :] = np.swapaxes(h[:, 0, :, 1, :], -1, -2)
        h[:, 2, :, 0, :] = np.swapaxes(h[:, 0, :, 2, :], -1, -2)
        h[:, 2, :, 1, :] = np.swapaxes(h[:, 1, :, 2, :], -1, -2)
        return self._rows, self._cols, h.reshape(len(p), 81).ravel()

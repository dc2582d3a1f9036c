"""A periodic cell: one pitch of an endless chain of scales, and its images in the next.

The closed-form kinematics of the scale-covered-beam literature (``docs/imbricated.md``)
hold for an endless chain bent uniformly: every scale turns alike and rests on the next.
A free-ended strip is not that chain (its last scale rests on nothing, and the deficit
runs along it), so the periodic laws are tested on a *cell*: one pitch ``p`` of membrane
carrying one scale of each group, with the next cell the image of this one under the
rigid motion ``T`` that carries the cell's left end onto its right end.

The map
    The cell's two ends are bodies with DOFs ``(X_L, Y_L, Th_L)`` and ``(X_R, Y_R, Th_R)``
    (its clamps: the left one held, the right one's position free, so the chain carries no
    force, and the turn between them prescribed). With ``alpha = Th_R - Th_L``,

        T(x) = X_R + R(alpha) (x - X_L),

    and the image ``G`` of a body ``M`` of the cell sits at ``X_G = T(X_M)``, turned by
    ``Th_G = Th_M + alpha``: at rest (a straight cell, ``alpha = 0``, ``X_R - X_L = (p,
    0)``) a translation by one pitch. The images are bodies of the contact (their DOFs
    ``n_dof + 3k ...``, filled from the cell's by :meth:`PeriodicImage.augment`), so the
    contact kernel and friction see the next cell's scales as bodies like any other; their
    energy is a function of the cell's DOFs through ``T``, and its derivatives come back
    by the chain rule (:meth:`PeriodicImage.pull_back`):
    ``g = J^T g_6``, ``H = J^T H_6 J + sum_k g_6,k d2G_k``.

What is counted once per cell
    The contact of a scale with its neighbour's image ``(S_i, T S_j)`` and within the cell
    ``(S_i, S_j)``; never two images (``(T S_i, T S_j)`` is the image of a pair already
    counted). The contact with the previous cell, ``(T^-1 S_j, S_i)``, is the image of
    ``(S_j, T S_i)``, counted. Scales reach only into the next cell's: a scale's plate that
    passes over the second next (an imbricated plate longer than a pitch) has the next one
    between them.

Equilibrium and the moment
    The cell's energy per pitch, minimised over its free DOFs with ``X_R`` free, is the
    endless chain's under a pure moment: the reaction at ``X_R`` (membrane and contact
    through ``T``) is the resultant across a cut of the chain, zero. The moment is the work
    conjugate of the turn per pitch: ``M = dPi/d alpha``, ``alpha = kappa p``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PeriodicImage"]


@dataclass(frozen=True, eq=False)
class PeriodicImage:
    """The images of a cell's bodies in the next cell (module docstring).

    Attributes
    ----------
    n_dof : int, the cell's DOFs; image ``k`` takes the augmented DOFs ``n_dof + 3 k`` to
        ``n_dof + 3 k + 2``
    masters : (n_images, 3) int64, the DOFs of the body each image copies
    left, right : (3,) int64, the DOFs of the cell's left and right ends
    """

    n_dof: int
    masters: np.ndarray
    left: np.ndarray
    right: np.ndarray

    @property
    def n_images(self) -> int:
        return len(self.masters)

    def image_dofs(self) -> np.ndarray:
        """(n_images, 3) the augmented DOFs of the images."""
        return self.n_dof + np.arange(3 * self.n_images).reshape(-1, 3)

    def augment(self, q: np.ndarray) -> np.ndarray:
        """``q`` (n_dof,) with the images' poses appended (n_dof + 3 n_images,)."""
        q = np.asarray(q, dtype=float)
        alpha = q[self.right[2]] - q[self.left[2]]
        c, s = np.cos(alpha), np.sin(alpha)
        d = q[self.masters[:, :2]] - q[self.left[:2]]
        poses = np.empty((self.n_images, 3))
        poses[:, 0] = q[self.right[0]] + c * d[:, 0] - s * d[:, 1]
        poses[:, 1] = q[self.right[1]] + s * d[:, 0] + c * d[:, 1]
        poses[:, 2] = q[self.masters[:, 2]] + alpha
        return np.concatenate([q, poses.ravel()])

    def carry(self, q: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Points (k, 2) of the cell at ``q`` carried into the next cell by ``T`` (length):
        for figures, the next cell's membrane and scales."""
        q = np.asarray(q, dtype=float)
        alpha = q[self.right[2]] - q[self.left[2]]
        c, s = np.cos(alpha), np.sin(alpha)
        d = np.asarray(points, dtype=float) - q[self.left[:2]]
        return q[self.right[:2]] + np.stack([c * d[:, 0] - s * d[:, 1],
                                             s * d[:, 0] + c * d[:, 1]], axis=1)

    def pull_back(self, q: np.ndarray, dofs: np.ndarray, gradient: np.ndarray,
                  hessian: np.ndarray | None = None, coupling: np.ndarray | None = None):
        """Pair terms on augmented DOFs, brought back onto the cell's by the chain rule.

        Parameters
        ----------
        q : (n_dof,) the cell's state
        dofs : (k, 6) int, the pairs' augmented DOFs ``(A, B)``
        gradient : (k, 6); hessian, coupling : (k, 6, 6) or None (or empty)

        Returns
        -------
        dofs (k, 12), gradient (k, 12), hessian (k, 12, 12) or None, coupling (k, 12, 12)
        or None. The columns are ``(A', B', right, left)``, ``A'`` the body ``A`` or, for
        an image, the body it copies; a pair without an image has zero columns on the ends
        (a DOF may appear twice in a row: the scatter sums the entries).
        """
        q = np.asarray(q, dtype=float)
        dofs = np.asarray(dofs, dtype=np.int64)
        k = len(dofs)
        alpha = q[self.right[2]] - q[self.left[2]]
        c, s = np.cos(alpha), np.sin(alpha)
        out = np.empty((k, 12), dtype=np.int64)
        out[:, 6:9], out[:, 9:12] = self.right, self.left
        jac = np.zeros((k, 6, 12))
        second = np.zeros((k, 12, 12))
        a = np.zeros(12)
        a[8], a[11] = 1.0, -1.0  # d alpha / d(columns)
        for side in (0, 1):
            cols = slice(3 * side, 3 * side + 3)
            body = dofs[:, cols]
            image = (body[:, 0] - self.n_dof) // 3
            is_image = body[:, 0] >= self.n_dof
            out[:, cols] = np.where(is_image[:, None],
                                    self.masters[np.where(is_image, image, 0)], body)
            plain = np.flatnonzero(~is_image)
            for i in range(3):
                jac[plain, 3 * side + i, 3 * side + i] = 1.0
            rows = np.flatnonzero(is_image)
            if not len(rows):
                continue
            master = out[rows, cols]
            d = q[master[:, :2]] - q[self.left[:2]]
            w = np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)
            x, y, th = 3 * side, 3 * side + 1, 3 * side + 2
            block = np.zeros((len(rows), 3, 12))
            block[:, 0, x], block[:, 0, y], block[:, 0, 6] = c, -s, 1.0
            block[:, 0, 9], block[:, 0, 10] = -c, s
            block[:, 0, 8], block[:, 0, 11] = -w[:, 1], w[:, 1]
            block[:, 1, x], block[:, 1, y], block[:, 1, 7] = s, c, 1.0
            block[:, 1, 9], block[:, 1, 10] = -s, -c
            block[:, 1, 8], block[:, 1, 11] = w[:, 0], -w[:, 0]
            block[:, 2, th], block[:, 2, 8], block[:, 2, 11] = 1.0, 1.0, -1.0
            jac[rows, 3 * side:3 * side + 3] = block
            # the image's position is second order in (alpha, d): its curvature, weighted
            # by the force on it
            dx, dy = np.zeros(12), np.zeros(12)
            dx[x], dx[9] = 1.0, -1.0
            dy[y], dy[10] = 1.0, -1.0
            aa = np.outer(a, a)
            adx = np.outer(a, dx) + np.outer(dx, a)
            ady = np.outer(a, dy) + np.outer(dy, a)
            gx, gy = gradient[rows, x], gradient[rows, y]
            second[rows] += ((-gx * w[:, 0] - gy * w[:, 1])[:, None, None] * aa
                             + (-gx * s + gy * c)[:, None, None] * adx
                             + (-gx * c - gy * s)[:, None, None] * ady)
        g12 = np.einsum("kab,ka->kb", jac, gradient)
        h12 = None
        if hessian is not None and np.size(hessian):
            h12 = np.einsum("kai,kab,kbj->kij", jac, hessian, jac) + second
        c12 = None
        if coupling is not None and np.size(coupling):
            c12 = np.einsum("kai,kab,kbj->kij", jac, coupling, jac)
        return out, g12, h12, c12

"""The total potential of a model and its exact derivatives with respect to all DOFs.

``Pi(q) = U_membrane(q) + U_contact(q)``; prescribed displacements are imposed by the
solver on the DOFs themselves, so their work appears as reactions (the gradient at those
DOFs). Beam ends tied to a rigid body go through the rigid-body map
``(x, y, theta) = (X + o_x(Theta), Y + o_y(Theta), Theta)``, ``o = R(Theta) o0``: the chain
rule adds ``J^T H J`` and the curvature of the map, ``g_x d2x/dTheta2 + g_y d2y/dTheta2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .assembly import Model
from .beam import beam_energy, beam_energy_gradient_hessian
from .bond import bond_energy, bond_energy_gradient_hessian
from .contact_assembly import contact_energy, contact_terms

__all__ = ["Evaluation", "element_coordinates", "energy", "evaluate"]


@dataclass(frozen=True)
class Evaluation:
    """Energy (force length), gradient (n_dof,) and dense Hessian (n_dof, n_dof) at ``q``."""

    energy: float
    membrane_energy: float
    contact_energy: float
    gradient: np.ndarray
    hessian: np.ndarray | None
    contacts: tuple = ()


def element_coordinates(model: Model, q: np.ndarray):
    """Element node coordinates (n_e, 6) through the rigid map, and current offsets."""
    qe = q[model.element_dofs]
    theta = qe[:, [2, 5]]
    c, s = np.cos(theta), np.sin(theta)
    o0 = model.element_offsets
    ox = c * o0[:, :, 0] - s * o0[:, :, 1]
    oy = s * o0[:, :, 0] + c * o0[:, :, 1]
    qe = qe.copy()
    qe[:, [0, 3]] += ox
    qe[:, [1, 4]] += oy
    return qe, ox, oy


def membrane_energy(model: Model, q: np.ndarray) -> float:
    """Strain energy of the membrane (and of the compliant bonds, if any), force length."""
    qe, _, _ = element_coordinates(model, q)
    energy = float(beam_energy(qe, model.l0, model.beta0, model.ea, model.ei).sum())
    if model.bonds is not None:
        b = model.bonds
        energy += float(bond_energy(q[b.dofs], b.a0, b.b0, b.t0, b.k_t, b.k_n).sum())
    return energy


def _bond_terms(model: Model, q: np.ndarray, gradient, hessian) -> float:
    b = model.bonds
    u_b, g_b, h_b = bond_energy_gradient_hessian(q[b.dofs], b.a0, b.b0, b.t0, b.k_t, b.k_n)
    gradient += np.bincount(b.dofs.ravel(), g_b.ravel(), minlength=model.n_dof)
    if hessian is not None:
        n = model.n_dof
        hessian += np.bincount(b.hessian_index, h_b.ravel(), minlength=n * n).reshape(n, n)
    return float(u_b.sum())


def _membrane_terms(model: Model, q: np.ndarray, with_hessian: bool):
    qe, ox, oy = element_coordinates(model, q)
    u_e, g_e, h_e = beam_energy_gradient_hessian(qe, model.l0, model.beta0, model.ea, model.ei)
    # J = d(node coords)/d(DOFs) is the identity but for the rotation columns 2 and 5:
    # J[:, r] = e_r - o_y e_x + o_x e_y (the rigid map), so J^T v touches only entries r,
    # and only on the elements with an end tied to a rigid body
    tied = np.flatnonzero(np.any(model.element_offsets != 0.0, axis=(1, 2)))
    ox, oy = ox[tied], oy[tied]
    g_q = g_e.copy()
    g_t = g_e[tied]
    for r, (ax, ay), k in ((2, (0, 1), 0), (5, (3, 4), 1)):
        g_q[tied, r] += -oy[:, k] * g_t[:, ax] + ox[:, k] * g_t[:, ay]
    n = model.n_dof
    gradient = np.bincount(model.element_dofs.ravel(), g_q.ravel(), minlength=n)
    if not with_hessian:
        return float(u_e.sum()), gradient, None
    h_t = h_e[tied]
    for r, (ax, ay), k in ((2, (0, 1), 0), (5, (3, 4), 1)):
        h_t[:, :, r] += -oy[:, k, None] * h_t[:, :, ax] + ox[:, k, None] * h_t[:, :, ay]
        h_t[:, r, :] += -oy[:, k, None] * h_t[:, ax, :] + ox[:, k, None] * h_t[:, ay, :]
    h_t[:, 2, 2] -= g_t[:, 0] * ox[:, 0] + g_t[:, 1] * oy[:, 0]
    h_t[:, 5, 5] -= g_t[:, 3] * ox[:, 1] + g_t[:, 4] * oy[:, 1]
    h_q = h_e
    h_q[tied] = h_t
    hessian = np.bincount(model.hessian_index, h_q.ravel(), minlength=n * n).reshape(n, n)
    return float(u_e.sum()), gradient, hessian


def energy(model: Model, q: np.ndarray) -> float:
    """Total potential ``U_membrane + U_contact`` at ``q``, force length."""
    return membrane_energy(model, q) + contact_energy(model, q)


def evaluate(model: Model, q: np.ndarray, with_hessian: bool = True) -> Evaluation:
    """Energy, gradient and (optionally) Hessian of the total potential at ``q``."""
    u_m, gradient, hessian = _membrane_terms(model, q, with_hessian)
    if model.bonds is not None:
        u_m += _bond_terms(model, q, gradient, hessian)
    u_c, contacts = contact_terms(model, q, gradient, hessian)
    return Evaluation(u_m + u_c, u_m, u_c, gradient, hessian, contacts)

"""The model's potential as one compiled function, for the compiled Newton solve.

:func:`potential_terms` and :func:`potential_energy` evaluate the whole potential of a
model without contact-dependent layout decisions: beams, the probe spring and the contact
*energy*. They fill the gradient and the banded tangent in the model's natural layout and
report whether a contact is active; the compiled Newton
(:mod:`scaledskin.studies.fast_newton`) hands the step back to the Python Newton as soon
as one is (contacts change the band's layout, see :mod:`.tangent`), so everything the fast
path returns is what :func:`.energy.evaluate` would have given. Bonded designs have no
compiled potential.

``data`` is the tuple built by :func:`compiled_potential`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from .beam import _set_add, _set_energy
from .contact_broad import body_boxes, candidate_pairs, without_jaw_pairs
from .contact_kernel import contact_energy_only
from .probe import _terms as _probe_terms

__all__ = ["CompiledPotential", "compiled_potential", "potential_energy", "potential_terms"]


@njit(cache=True, error_model="numpy")
def _contact_energy(data, q):
    (_, _, _, _, _, _, _, _, _, _, body_dofs, poly_ref, poly_nv, poly_length, body_first_poly,
     body_modulus, law, _, first_jaw, side) = data
    if body_dofs.shape[0] < 2:
        return 0.0
    pairs = without_jaw_pairs(candidate_pairs(
        body_boxes(q, body_dofs, poly_ref, poly_nv, body_first_poly)), first_jaw, side)
    return contact_energy_only(q, body_dofs, poly_ref, poly_nv, poly_length, body_first_poly,
                               body_modulus, pairs, law[0], law[1], law[2], law[3], law[4])


@njit(cache=True, error_model="numpy")
def potential_energy(data, q):
    """Total potential at ``q`` (force length), contact included."""
    dofs, offsets, l0, c0, s0, ea, ei, probe_dofs, probe_offset, probe_k = data[:10]
    total = _set_energy(q, dofs, offsets, l0, c0, s0, ea, ei)
    for k in range(probe_dofs.shape[0]):
        total += _probe_terms(q, probe_dofs[k], probe_offset[k], probe_k[k], False)[0]
    return total + _contact_energy(data, q)


@njit(cache=True, error_model="numpy")
def potential_terms(data, q, gradient, band):
    """Fill ``gradient`` (zeroed, n_dof) and ``band`` (zeroed, kd + 1, m; empty: no
    tangent). Returns ``(membrane energy, probe energy, contact energy)``; a positive
    contact energy means a contact is active and the derivatives lack it."""
    dofs, offsets, l0, c0, s0, ea, ei, probe_dofs, probe_offset, probe_k = data[:10]
    position = data[17]
    u_m = _set_add(q, dofs, offsets, l0, c0, s0, ea, ei, position, gradient, band)
    u_p = 0.0
    want_h = band.shape[1] > 0
    for k in range(probe_dofs.shape[0]):
        u, g, h = _probe_terms(q, probe_dofs[k], probe_offset[k], probe_k[k], want_h)
        u_p += u
        for a in range(4):
            gradient[probe_dofs[k, a]] += g[0, a]
        if want_h:
            for a in range(4):
                pa = position[probe_dofs[k, a]]
                for b in range(4):
                    pb = position[probe_dofs[k, b]]
                    if pa >= 0 and 0 <= pb <= pa:
                        band[pa - pb, pb] += h[0, a, b]
    return u_m, u_p, _contact_energy(data, q)


@dataclass(frozen=True, eq=False)
class CompiledPotential:
    """What the compiled Newton needs: the potential's ``data``, the natural layout's half
    bandwidth ``kd`` and size ``m``, and ``evaluation(parts, gradient, band)`` that wraps a
    result as the model's :class:`~.energy.Evaluation`."""

    data: tuple
    kd: int
    size: int
    evaluation: object


def compiled_potential(model) -> CompiledPotential | None:
    """The compiled potential of ``model``; None for sets it does not cover (bonds, a
    periodic cell's images)."""
    from .energy import Evaluation  # here: energy imports this module's users
    from .tangent import BandedTangent

    kinds = [s.kind for s in model.elements]
    if any(k not in ("beam", "probe") for k in kinds):
        return None
    if model.contact is not None and model.contact.image is not None:
        return None  # a periodic cell's images are not DOFs of the compiled potential
    beams = model.beams
    probes = [s for s in model.elements if s.kind == "probe"]
    probe_dofs = (np.concatenate([p.dofs for p in probes]) if probes
                  else np.zeros((0, 4), dtype=np.int64))
    probe_offset = (np.array([p.offset for p in probes]) if probes else np.zeros((0, 2)))
    probe_k = np.array([p.stiffness for p in probes], dtype=float)
    side = np.zeros(0, dtype=np.int64)
    if model.contact is not None:
        c = model.contact.packed
        side = c.sides
        contact = (c.body_dofs, c.poly_ref, c.poly_nv, c.poly_length, c.body_first_poly,
                   c.body_modulus,
                   np.array([c.width, c.c1, c.c2, c.regularization, c.facing_tolerance]))
    else:
        contact = (np.zeros((0, 3), dtype=np.int64), np.zeros((0, 4, 2)),
                   np.zeros(0, dtype=np.int64), np.zeros(0),
                   np.zeros(1, dtype=np.int64), np.zeros(0), np.ones(5))
    layout = model.layouts.base
    data = (beams.dofs, beams.offsets, beams.l0, beams.cos0, beams.sin0, beams.ea, beams.ei,
            probe_dofs, probe_offset, probe_k, *contact, layout.position,
            len(model.rigid_bodies), side)

    def evaluation(parts, gradient, band):
        u_m, u_p = float(parts[0]), float(parts[1])
        return Evaluation(u_m + u_p, u_m, 0.0, gradient, BandedTangent(band), None, u_p)

    return CompiledPotential(data, layout.kd, layout.size, evaluation)

"""The total potential of a model and its exact derivatives: the element sets, summed.

``Pi(q) = sum over the model's element sets (beams, bonds, the probe spring) + contact``.
Prescribed displacements are imposed by the solver on the DOFs themselves, so their work
appears as reactions (the gradient at those DOFs). :func:`energy` is the energy alone (the
line search's trials); :func:`evaluate` adds the gradient on every DOF and, on request, the
banded tangent on the free DOFs (:mod:`.tangent`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .assembly import Model
from .contact import BodyContact
from .contact_kernel import ContactTable
from .friction import FrictionHistory, FrictionTerms
from .tangent import BandedTangent, add_coupling, add_terms

__all__ = ["Evaluation", "dense_hessian", "element_coordinates", "energy", "evaluate"]


@dataclass(frozen=True, eq=False)
class Evaluation:
    """The potential at one state.

    ``energy`` = ``membrane_energy`` (beams and bonds) + ``contact_energy`` +
    ``probe_energy`` (the probe spring and any dead load's potential), force length, plus
    with friction its incremental potential (:mod:`.friction`: what the step's Newton
    descends; :attr:`stored_energy` is what the skin stores, the stick springs'
    ``friction_energy`` included);
    ``gradient`` (n_dof,); ``tangent`` the free-free Hessian
    (:class:`~.tangent.BandedTangent`, or None; with friction's coupling beside it);
    ``contacts`` the penetrating vertices; ``friction`` the frictional terms
    (:class:`~.friction.FrictionTerms`) where friction acts.
    """

    energy: float
    membrane_energy: float
    contact_energy: float
    gradient: np.ndarray
    tangent: BandedTangent | None
    contact_table: ContactTable | None = None
    probe_energy: float = 0.0
    friction_energy: float = 0.0
    friction: FrictionTerms | None = None

    @property
    def stored_energy(self) -> float:
        """The energy the skin stores (force length): membrane, contact and the stick
        springs of friction; not a probe's spring nor a dead load's potential, whose work
        the energy balance counts as done on the skin."""
        return self.membrane_energy + self.contact_energy + self.friction_energy

    @property
    def n_contacts(self) -> int:
        """Number of penetrating vertices."""
        return 0 if self.contact_table is None else self.contact_table.n_records

    @cached_property
    def contacts(self) -> tuple[BodyContact, ...]:
        """The penetrating vertices (built on first use)."""
        return () if self.contact_table is None else self.contact_table.body_contacts()


def element_coordinates(model: Model, q: np.ndarray) -> np.ndarray:
    """Beam end coordinates (n_e, 6) ``[x1, y1, th1, x2, y2, th2]`` through the rigid map."""
    return model.beams.coordinates(q)


def energy(model: Model, q: np.ndarray, friction: FrictionHistory | None = None,
           frozen: dict | None = None) -> float:
    """Total potential at ``q``, force length (no derivatives); with a frictional model
    and its history, friction's incremental potential added, the Coulomb limits of
    ``frozen`` held (:meth:`.friction.FrictionSet.terms`)."""
    total = sum(s.energy(q) for s in model.elements)
    if model.contact is None:
        return float(total)
    if friction is None or model.contact.friction is None:
        return float(total + model.contact.energy(q))
    contact = model.contact.terms(q, False)  # one contact search: energy and records
    return float(total + contact.energy
                 + model.contact.friction.potential(q, contact.table, friction, frozen))


def _add(element_set, q, position, gradient, band) -> float:
    """One set's terms into the assembled arrays; a set may offer a fused ``add_to``."""
    fused = getattr(element_set, "add_to", None)
    if fused is not None:
        return fused(q, position, gradient, band)
    u, g_e, h_e = element_set.energy_gradient_hessian(q, band.shape[1] > 0)
    add_terms(element_set.dofs, g_e, h_e, position, gradient, band)
    return u


def evaluate(model: Model, q: np.ndarray, with_hessian: bool = True,
             friction: FrictionHistory | None = None,
             frozen: dict | None = None) -> Evaluation:
    """Energy, gradient and (optionally) the banded free-free tangent at ``q``; with a
    frictional model, ``friction`` the history of the last converged state (None: no
    friction is evaluated)."""
    contact = model.contact.terms(q, with_hessian) if model.contact is not None else None
    layout = model.layouts.layout(None if contact is None else contact.dofs)
    gradient = np.zeros(model.n_dof)
    band = layout.empty() if with_hessian else _NO_BAND
    u_m = u_p = 0.0
    for element_set in model.elements:
        u = _add(element_set, q, layout.position, gradient, band)
        if element_set.kind in ("probe", "load"):  # the study's, not the strip's
            u_p += u
        else:
            u_m += u
    u_c, table = 0.0, None
    if contact is not None:
        if len(contact.dofs):
            add_terms(contact.dofs, contact.gradient,
                      contact.hessian if with_hessian else _NO_HESSIAN, layout.position,
                      gradient, band)
        u_c, table = contact.energy, contact.table
    terms, u_f, u_inc, coupling = None, 0.0, 0.0, None
    if friction is not None and contact is not None and model.contact.friction is not None:
        terms = model.contact.friction.terms(q, table, friction, with_hessian, frozen)
        if len(terms.dofs):
            u_f, u_inc = terms.energy, terms.potential
            add_terms(terms.dofs, terms.gradient,
                      terms.tangent if with_hessian else _NO_HESSIAN,
                      layout.position, gradient, band)
            if with_hessian and terms.slipping.any():
                coupling = np.zeros((2 * band.shape[0] - 1, band.shape[1]), order="F")
                add_coupling(terms.dofs, terms.coupling, layout.position, coupling)
        else:
            terms = None
    return Evaluation(u_m + u_c + u_p + u_inc, u_m, u_c, gradient,
                      BandedTangent(band, layout.order, coupling) if with_hessian else None,
                      table, u_p, u_f, terms)


_NO_BAND = np.zeros((1, 0))
_NO_HESSIAN = np.zeros((0, 0, 0))


def dense_hessian(model: Model, q: np.ndarray) -> np.ndarray:
    """The full (n_dof, n_dof) Hessian, prescribed DOFs included (tests, diagnostics)."""
    n = model.n_dof
    hessian = np.zeros((n, n))
    sets = [(s.dofs, s.energy_gradient_hessian(q, True)[2]) for s in model.elements]
    if model.contact is not None:
        c = model.contact.terms(q, True)
        sets.append((c.dofs, c.hessian))
    for dofs, h_e in sets:
        for e in range(len(dofs)):
            hessian[np.ix_(dofs[e], dofs[e])] += h_e[e]
    return hessian

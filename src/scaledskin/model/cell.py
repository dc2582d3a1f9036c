"""The periodic cell of a chain design: one pitch, its scales, and the next cell's images.

A *chain* is a design whose every scale group repeats at one pitch ``p`` (uniform
positions, at least two scales). Its cell (:func:`cell_design`) is a membrane ``p`` long
carrying one scale of each group at its offset modulo ``p``, the cell's ends in the middle
of the widest bare stretch (a single group's scale centred), straight at rest;
:func:`cell_model` builds it
with the right end's position free and the next cell's scales as images
(:mod:`.periodic`), so that the cell is the endless chain. The cell is not a design a user
draws: it is one pitch of a slender chain, so the slender-strip check of a design (which
the chain passed) does not apply to it, and it is built without it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..design import Design, DesignError, Imperfection, Membrane
from .assembly import Model, build_model
from .contact_element import ContactElements
from .contact_kernel import ContactSet, pack_bodies
from .friction import FrictionSet
from .layout import MIN_FREE_FRACTION
from .periodic import PeriodicImage
from .tangent import LayoutCache

__all__ = ["cell_design", "cell_model", "chain_pitch"]

#: how closely a chain's scales must repeat, of the pitch
PITCH_TOLERANCE = 1e-9


def chain_pitch(design: Design) -> float:
    """The pitch ``p`` (length) at which every scale group of ``design`` repeats; raises
    :class:`DesignError` naming the group that does not."""
    if not design.scales:
        raise DesignError("a periodic cell needs a chain of scales; the design has none")
    pitch = None
    for i, group in enumerate(design.scales):
        starts = np.array(group.scale_starts(design.membrane.length)[0], dtype=float)
        if len(starts) < 2:
            raise DesignError(f"`scales.{i}` has {len(starts)} scale: a chain repeats, so a "
                              "periodic cell needs at least two scales in every group")
        steps = np.diff(np.sort(starts))
        here = float(steps.mean())
        if np.abs(steps - here).max() > PITCH_TOLERANCE * here:
            raise DesignError(
                f"`scales.{i}`: the scales are not evenly spaced (pitches {steps.min():.6g} "
                f"to {steps.max():.6g}); a periodic cell needs one pitch")
        if pitch is not None and abs(here - pitch) > PITCH_TOLERANCE * pitch:
            raise DesignError(f"`scales.{i}` repeats at {here:.6g}, `scales.0` at "
                              f"{pitch:.6g}: a periodic cell needs one pitch for every group")
        pitch = here
    return float(pitch)


def cell_design(design: Design) -> Design:
    """One pitch of the chain ``design`` (module docstring): the same membrane section,
    scales, bond, contact law, limits and element length, ``p`` long, straight, its ends
    in the middle of the widest stretch of membrane that no scale's base covers (so that
    no scale straddles them). Raises :class:`DesignError` where the bases cover the whole
    pitch."""
    pitch = chain_pitch(design)
    bases = []
    for group in design.scales:
        starts, length = group.scale_starts(design.membrane.length)
        bases.append((min(starts) % pitch, length))
    origin = _widest_gap(bases, pitch, design)
    groups = []
    for group, (x0, length) in zip(design.scales, bases, strict=True):
        groups.append(group.model_copy(update={"positions": [(x0 - origin) % pitch],
                                               "length": length, "count": None,
                                               "gap": None}))
    membrane = Membrane.model_construct(**{**dict(design.membrane), "length": pitch})
    mesh = design.mesh.model_copy(update={"max_element_length": design.element_length_limit})
    name = f"{design.name or 'design'} (periodic cell)"
    return Design.model_construct(**{**dict(design), "membrane": membrane,
                                     "scales": tuple(groups), "mesh": mesh, "name": name,
                                     "imperfection": Imperfection(curvature_star=0.0)})


def _widest_gap(bases: list[tuple[float, float]], pitch: float, design: Design) -> float:
    """The middle of the widest bare stretch of the pitch, ``bases`` the scales' ``(x0 mod
    p, length)`` (length units): where the cell's ends go. The bases and their copies a
    pitch either side are merged, so that a base running past ``p`` covers the start of
    the next pitch too."""
    spans = sorted((x0 + k * pitch, x0 + length + k * pitch)
                   for x0, length in bases for k in (-1, 0, 1))
    merged = [list(spans[0])]
    for a, b in spans[1:]:
        if a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    best, where = -1.0, 0.0
    for (_, a), (b, _) in zip(merged[:-1], merged[1:], strict=True):
        middle = 0.5 * (a + b)
        if 0.0 <= middle < pitch and b - a > best:
            best, where = b - a, middle
    if not best > 2 * MIN_FREE_FRACTION * pitch:
        raise DesignError(f"{design.name or 'the design'}: the scales' bases cover the whole "
                          "pitch, so a periodic cell has nowhere to end; leave a gap")
    return where


def cell_model(design: Design) -> Model:
    """The periodic cell of the chain ``design``, ready for pure bending: the left end
    held (its turn prescribed by the study), the right end's position free, the right end's
    turn prescribed; the contact of the cell's scales with each other and with the next
    cell's images (:class:`.periodic.PeriodicImage`). Raises :class:`DesignError` where a
    scale and an image interpenetrate at rest."""
    cell = cell_design(design)
    model = build_model(cell)
    left, right = model.bodies[0], model.bodies[-1]
    free = np.union1d(model.free_dofs, right.dofs[:2])
    scales = model.rigid_bodies
    image = PeriodicImage(model.n_dof, np.array([b.dofs for b in scales], dtype=np.int64),
                          np.asarray(left.dofs), np.asarray(right.dofs))
    shift = np.array([cell.membrane.length, 0.0])
    images = tuple(dataclasses.replace(b, dofs=d, reference_point=b.reference_point + shift)
                   for b, d in zip(scales, image.image_dofs(), strict=True))
    law = cell.contact
    packed = ContactSet(*pack_bodies(scales + images), width=float(cell.membrane.width),
                        c1=float(law.c1), c2=float(law.c2),
                        regularization=float(law.regularization),
                        first_jaw=len(scales),  # images last: two images never touch
                        body_side=np.zeros(2 * len(scales), dtype=np.int64))
    mu = np.array([m for b in scales + images
                   for m in (b.frictions or (0.0,) * len(b.polygons))], dtype=float)
    friction = FrictionSet(packed, mu, image=image) if (mu > 0.0).any() else None
    contact = ContactElements(packed, friction=friction, image=image)
    model = dataclasses.replace(
        model, jaws=(), contact=contact, free_dofs=free,
        layouts=LayoutCache(free, model.n_dof, [s.dofs for s in model.elements]))
    _check_rest(model, cell)
    return model


def _check_rest(model: Model, cell: Design) -> None:
    """No scale cuts into another or into an image at rest."""
    table = model.contact.terms(model.q_ref, False).table
    if table.n_records:
        n = len(model.rigid_bodies)
        a, b = (int(x) for x in table.bodies[0])
        pitch = cell.membrane.length
        where = [f"the {'next ' if k >= n else ''}cell's scale at x = "
                 f"{model.rigid_bodies[k % n].reference_point[0] + (k >= n) * pitch:.6g}"
                 for k in (a, b)]
        raise DesignError(
            f"in the periodic cell of {cell.name!r}, {where[0]} and {where[1]} interpenetrate "
            "at rest: the chain's scales overlap; space them farther apart or make them "
            "thinner")

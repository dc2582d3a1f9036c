"""Validated, immutable design inputs: the membrane, its scales, imperfection, mesh, contact.

A design is read from a TOML file (:func:`load_design`) or built from a mapping
(:func:`design_from_dict`). Units are the user's, consistent throughout (the examples use
mm, N and MPa, so energies are N mm). Every input error is raised as a :class:`DesignError`
that names the key, the value and the fix; unknown keys are errors, so a typo is never
silently ignored.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

__all__ = [
    "Bond",
    "Classification",
    "Contact",
    "Design",
    "DesignError",
    "Imperfection",
    "Limits",
    "Membrane",
    "Mesh",
    "ScaleGroup",
    "Units",
    "design_from_dict",
    "load_design",
    "read_toml",
]


#: the least ratio of membrane length to thickness (beam theory holds for slender members)
MIN_SLENDERNESS = 5.0
#: the most a scale may be thicker than long
MAX_SCALE_ASPECT = 10.0


class DesignError(ValueError):
    """A design that cannot be simulated; the message names the key, the value and the fix."""


def _plain_number(value: Any) -> Any:
    """numpy scalars as Python numbers, so designs built in code validate like TOML ones."""
    return value.item() if hasattr(value, "item") and hasattr(value, "dtype") else value


_Number = BeforeValidator(_plain_number)
# strict: a string or a boolean is not silently read as a number
PositiveFloat = Annotated[float, _Number, Field(gt=0, allow_inf_nan=False, strict=True)]
FiniteFloat = Annotated[float, _Number, Field(allow_inf_nan=False, strict=True)]


class _Frozen(BaseModel):
    # infinity (a limit switched off) is written "Infinity" in JSON, and read back
    model_config = ConfigDict(frozen=True, extra="forbid", strict=False,
                              ser_json_inf_nan="constants")

    def model_copy(self, *, update: dict[str, Any] | None = None, deep: bool = False):
        """A copy with the fields in ``update`` replaced, validated as a new object (the
        copy of pydantic's base class skips validation, so a gap that made scales of
        negative length would run); raises :class:`DesignError` naming the problem."""
        if not update:
            return super().model_copy(deep=deep)
        unknown = sorted(set(update) - set(type(self).model_fields))
        if unknown:
            raise DesignError(f"model_copy: {type(self).__name__} has no field "
                              f"{', '.join(map(repr, unknown))}")
        data = {name: getattr(self, name) for name in type(self).model_fields}
        data.update(update)
        try:
            return type(self).model_validate(data)
        except ValidationError as exc:
            lines = [_format_error(error) for error in exc.errors()]
            raise DesignError(f"model_copy of a {type(self).__name__}: invalid\n  - "
                              + "\n  - ".join(lines)) from None


class Membrane(_Frozen):
    """The soft strip: length ``L_m``, thickness ``t_m``, width ``w``, modulus ``E``.

    ``second_moment`` (``I``) and ``area`` (``A``) default to ``w t_m^3 / 12`` and ``w t_m``.
    """

    length: PositiveFloat
    thickness: PositiveFloat
    width: PositiveFloat
    modulus: PositiveFloat
    second_moment: PositiveFloat | None = None
    area: PositiveFloat | None = None

    @property
    def bending_stiffness(self) -> float:
        """``E I``, force times length squared."""
        # products, not powers: a float power that overflows raises instead of giving inf
        t = self.thickness
        second_moment = self.second_moment or self.width * t * t * t / 12.0
        return self.modulus * second_moment

    @property
    def axial_stiffness(self) -> float:
        """``E A``, force."""
        return self.modulus * (self.area or self.width * self.thickness)

    @property
    def euler_load(self) -> float:
        """Clamped-clamped Euler load ``4 pi^2 E I / L_m^2``, force."""
        return 4.0 * math.pi**2 * self.bending_stiffness / self.length**2


#: the steepest slant of a scale's side faces, degrees from the membrane's normal
MAX_SLANT = 80.0
#: the shapes a scale group may have (:func:`scaledskin.model.layout.scale_outline`)
SHAPES = ("rectangle", "parallelogram", "trapezoid", "polygon", "imbricated")


class ScaleGroup(_Frozen):
    """A group of identical rigid scales on one face (or both).

    Either a uniform layout (``count`` and ``gap``: equal gaps between scales and at both
    ends, so ``length = (L_m - (count + 1) gap) / count``) or an explicit one
    (``positions``, the left ends ``x0`` of the scales, and ``length``). Lengths and gaps
    are measured on the membrane's surface: ``length`` is the bonded base of each scale,
    ``gap`` the bare membrane between two bases.

    ``shape`` (the scale's section, drawn in the README's design reference):

    - ``"rectangle"`` (default): the base, ``thickness`` tall.
    - ``"parallelogram"``: the side faces tilted by ``slant`` degrees from the membrane's
      normal, the top face shifted by ``thickness tan(slant)`` toward the right clamp
      (negative ``slant``: toward the left one), so a scale leans over its neighbour's gap.
    - ``"trapezoid"``: both side faces tilted by ``slant`` degrees inward (the top face
      ``length - 2 thickness tan(slant)`` long; a negative ``slant`` widens it).
    - ``"polygon"``: any convex polygon, ``vertices`` ``[[x, y], ...]`` in the scale's own
      frame and units of the scale: ``x`` along the membrane from the base's left end in
      units of ``length``, ``y`` away from the membrane's surface in units of
      ``thickness`` (so the lowest vertex has ``y = 0`` and the highest ``y = 1``; the
      base is bonded from ``x = 0`` to ``1``). Either orientation.
    - ``"imbricated"``: a plate ``plate_length`` long and ``thickness`` thick, inclined at
      ``inclination`` degrees to the membrane, its underside rising from the left end of its
      foot (the pivot) toward the right clamp, over the next scale, as on fish skin. The
      foot, the attached length bonded to the membrane, is the scale's ``length`` (so
      ``count`` and ``gap`` space the feet). The section is the convex hull of the plate
      and its foot: a thin wedge fills the space under the plate from the foot's end to
      the plate's tip (the plate's top face, which the next scale's tip meets, is the
      plate's own). Neighbours overlap in plan.

    On the bottom face the section is mirrored across the membrane (its ``y`` points down).
    """

    face: Literal["top", "bottom", "both"]
    thickness: PositiveFloat
    contact_modulus: PositiveFloat
    count: Annotated[int, _Number, Field(ge=1, strict=True)] | None = None
    gap: Annotated[float, _Number, Field(ge=0, allow_inf_nan=False, strict=True)] | None = None
    positions: tuple[FiniteFloat, ...] | None = None
    length: PositiveFloat | None = None
    shape: Literal["rectangle", "parallelogram", "trapezoid", "polygon",
                   "imbricated"] = "rectangle"
    slant: Annotated[float, _Number, Field(gt=-MAX_SLANT, lt=MAX_SLANT, allow_inf_nan=False,
                                          strict=True)] | None = None
    vertices: tuple[tuple[FiniteFloat, FiniteFloat], ...] | None = None
    inclination: Annotated[float, _Number, Field(gt=0, lt=90, allow_inf_nan=False,
                                                strict=True)] | None = None
    plate_length: PositiveFloat | None = None
    #: Coulomb's coefficient of the scales' faces (dimensionless, >= 0; 0: frictionless,
    #: the paper's model); two scales touch with the smaller of their coefficients
    #: (:mod:`scaledskin.model.friction`)
    friction: Annotated[float, _Number, Field(ge=0, allow_inf_nan=False, strict=True)] = 0.0

    @model_validator(mode="after")
    def _one_shape(self) -> ScaleGroup:
        needs = {"rectangle": (), "parallelogram": ("slant",), "trapezoid": ("slant",),
                 "polygon": ("vertices",),
                 "imbricated": ("inclination", "plate_length")}[self.shape]
        for name in ("slant", "vertices", "inclination", "plate_length"):
            given = getattr(self, name) is not None
            if name in needs and not given:
                raise ValueError(f"shape = {self.shape!r} needs `{name}`; add it")
            if given and name not in needs:
                raise ValueError(f"`{name}` is not used by shape = {self.shape!r}; remove it, "
                                 f"or give the shape that uses it")
        if self.vertices is not None:
            from .model.layout import check_vertices  # local: layout depends on this module

            check_vertices(self.vertices)
        return self

    @model_validator(mode="after")
    def _one_layout(self) -> ScaleGroup:
        if self.positions is None:
            if self.count is None or self.gap is None:
                raise ValueError(
                    "a scale group needs either `count` and `gap` (uniform layout) or "
                    "`positions` and `length` (explicit layout)"
                )
            if self.length is not None:
                raise ValueError(
                    "`length` follows from `count` and `gap` in a uniform layout; "
                    "remove it, or give `positions` instead of `count` and `gap`"
                )
        else:
            if self.length is None:
                raise ValueError("an explicit layout (`positions`) needs the scale `length`")
            if self.gap is not None:
                raise ValueError("`gap` is for uniform layouts; remove it when giving `positions`")
            if len(self.positions) == 0:
                raise ValueError("`positions` is empty; give at least one scale position")
            if self.count is not None and self.count != len(self.positions):
                raise ValueError(
                    f"`count` = {self.count} but {len(self.positions)} positions are given; "
                    "remove `count` or make them agree"
                )
        return self

    @property
    def faces(self) -> tuple[str, ...]:
        """The faces this group covers, ``("top",)``, ``("bottom",)`` or both."""
        return ("top", "bottom") if self.face == "both" else (self.face,)

    def scale_starts(self, membrane_length: float) -> tuple[tuple[float, ...], float]:
        """Left ends of the scales and their common length, in length units."""
        if self.positions is not None:
            return tuple(self.positions), float(self.length)
        count, gap = int(self.count), float(self.gap)
        length = (membrane_length - (count + 1) * gap) / count
        return tuple(gap + i * (length + gap) for i in range(count)), length


class Imperfection(_Frozen):
    """Initial curvature of the free membrane, ``kappa* = kappa L_m`` (sign: + bows to +y)."""

    curvature_star: FiniteFloat = 1e-4


class Mesh(_Frozen):
    """Discretisation of the free membrane segments.

    Each free segment gets ``max(elements_per_segment, ceil(length / max_element_length))``
    beam elements; ``max_element_length`` defaults to ``L_m / 40``, so a bare strip gets 40.
    """

    elements_per_segment: Annotated[int, _Number, Field(ge=1, le=10_000, strict=True)] = 8
    max_element_length: PositiveFloat | None = None
    #: the most beam elements a design may ask for (a guard on memory and time: raise it to
    #: mesh finer on purpose)
    max_elements: Annotated[int, _Number, Field(ge=1, strict=True)] = 20_000


class Contact(_Frozen):
    """Scale-to-scale contact law ``F_ct = c1 L w E_ct (delta_p / L)^c2``.

    Below ``delta_p = regularization * L`` the force is replaced by a quadratic that matches
    the force and its slope there (finite stiffness at first touch). With the paper's
    stiff scales every contact works in that zone as a stiff penalty; results do not depend
    on the value (tested at 1e-2 and 1e-4).
    """

    c1: PositiveFloat = 1.1
    c2: Annotated[float, _Number, Field(gt=0, le=1, allow_inf_nan=False, strict=True)] = 0.23
    regularization: Annotated[float, _Number, Field(gt=0, lt=0.1, allow_inf_nan=False,
                                                 strict=True)] = 1e-2

    @field_validator("regularization")
    @classmethod
    def _resolvable(cls, value: float) -> float:
        if value < MIN_REGULARIZATION:
            raise ValueError(
                f"regularization = {value:g} is below {MIN_REGULARIZATION:g}: the stiffness "
                "at first touch grows as regularization^(c2 - 1), and below 1e-4 Newton "
                "stalls at the first contact (the paper's experiment diverges there at 1e-6); "
                f"give {MIN_REGULARIZATION:g} or more (results agree from 1e-2 to 1e-4)")
        return value


#: the smallest contact regularisation (a fraction of the scale length) Newton resolves
MIN_REGULARIZATION = 1e-4


class Bond(_Frozen):
    """A compliant bond between each scale and the membrane (an option; default: rigid).

    ``kind = "layer"`` (default) is the adhesive layer below; ``kind = "hinge"`` is the
    model of the scale-covered-beam literature (Ghosh, Ebrahimi and Vaziri): each scale
    pinned at the left end of its foot, on the membrane's surface, by stiff springs
    (``pin_stiffness``, default ``100 E w``) and turning against the membrane there by a
    rotational spring ``hinge_stiffness`` (force length per radian; default the foot's on
    the layer, :meth:`hinge_stiffness_for`). ``docs/hinge.md`` says where the estimate
    comes from and how the literature calibrates its own.

    The paper bonds scales perfectly, so the membrane under a scale is rigid and only the
    gaps bend. With a ``[bond]`` table the membrane under the scales is meshed too and each
    scale is tied to the nodes beneath it by an elastic layer of thickness ``thickness``,
    modulus ``modulus`` and shear modulus ``shear_modulus`` (springs
    ``k_n = E_b w l / h_b`` and ``k_t = G_b w l / h_b`` over each node's tributary length
    ``l``). Defaults model the membrane's own half thickness as the layer: ``E_b = E``,
    ``G_b = E_b / 3`` (incompressible), ``h_b = t_m / 2``.

    The layer's modulus is a free parameter: measure it for your bond. It also biases
    one-face designs toward mode Ie (on the paper's experiment with ``E_b = 1.03`` MPa a
    ``curvature_star`` of -5e-4 still ends in Ie, -2e-3 in Ii): check the mode reached.
    """

    modulus: PositiveFloat | None = None
    shear_modulus: PositiveFloat | None = None
    thickness: PositiveFloat | None = None
    kind: Literal["layer", "hinge"] = "layer"
    hinge_stiffness: PositiveFloat | None = None
    pin_stiffness: PositiveFloat | None = None

    @model_validator(mode="after")
    def _hinge_keys(self) -> Bond:
        if self.kind == "layer" and (self.hinge_stiffness, self.pin_stiffness) != (None, None):
            raise ValueError("`hinge_stiffness` and `pin_stiffness` belong to kind = "
                             "\"hinge\"; remove them or set kind = \"hinge\"")
        return self

    def hinge_stiffness_for(self, membrane: Membrane, foot: float) -> float:
        """The hinge's rotational stiffness ``k_r`` (force length / rad): given, or the
        foot's on the bond layer, ``E_b w a^3 / (12 h_b)`` for a foot ``a`` long (the
        layer's normal springs, ``E_b w / h_b`` per length, at lever arms ``x`` from the
        foot's middle: ``int x^2 dx = a^3 / 12``)."""
        if self.hinge_stiffness is not None:
            return self.hinge_stiffness
        return (self.modulus_for(membrane) * membrane.width * foot**3
                / (12.0 * self.thickness_for(membrane)))

    def pin_stiffness_for(self, membrane: Membrane) -> float:
        """The pin's translational stiffness (force / length): given, or ``100 E w``, stiff
        against the membrane's own ``E w`` per unit strain."""
        return self.pin_stiffness or 100.0 * membrane.modulus * membrane.width

    def modulus_for(self, membrane: Membrane) -> float:
        return self.modulus or membrane.modulus

    def shear_modulus_for(self, membrane: Membrane) -> float:
        return self.shear_modulus or self.modulus_for(membrane) / 3.0

    def thickness_for(self, membrane: Membrane) -> float:
        return self.thickness or 0.5 * membrane.thickness


#: a limit: a positive number, or ``inf`` for none
_Limit = Annotated[float, _Number, Field(gt=0, strict=True)]


class Limits(_Frozen):
    """Where the model stops being trusted: a landscape's probe that would carry the strip
    past one of these before the mirrored mode I is *jammed* (the design locks), at the
    first state beyond it. ``inf`` switches a limit off.

    ``membrane_strain``: the largest axial strain of a free membrane element,
    ``|l / l0 - 1|``. The membrane is linear elastic; an elastomer such as the paper's
    polyurethane is far from linear beyond some 20 % (and the bonds of its scales fail
    before it tears). ``bond_stress_star``: the largest contact force on a scale per bonded
    area, ``F_ct / (L w)``, over the membrane's modulus: the stress with which a contact
    pulls a scale off its bond. 0.2 of the paper's 4.5 MPa is 0.9 MPa, the order of a
    cyanoacrylate bond's strength on polyurethane (the experiment's jammed designs failed by
    delamination). ``docs/validation.md`` shows how each paper design's verdict depends on
    both values.
    """

    membrane_strain: _Limit = 0.2
    bond_stress_star: _Limit = 0.2

    @field_validator("membrane_strain", "bond_stress_star", mode="before")
    @classmethod
    def _null_is_off(cls, value):
        """``null`` is a limit switched off: JSON (a study's summary) has no spelling for
        infinity, and writes ``inf`` as ``null``."""
        return math.inf if value is None else value


class Classification(_Frozen):
    """How a landscape names and judges its modes (the two constants that decide verdicts).

    ``mode_ii_lobe``: an S-shaped state is mode II when its smaller lobe reaches this
    fraction of the larger one (the paper's mode II shifted toward the intrados of a
    one-face design has lobes of about 10 %; below, the shape is a mode I with a ripple).
    ``mode_reach_star``: a mode is stable when the descent of the free system from it
    settles within this distance of it (times ``L_m``, on the mid-point) on a positive
    definite tangent; from an unstable mode it slides away much farther (to the next mode,
    0.05-0.2 ``L_m`` on the paper's designs).
    """

    mode_ii_lobe: Annotated[float, _Number, Field(gt=0, lt=1, allow_inf_nan=False,
                                                 strict=True)] = 0.05
    mode_reach_star: Annotated[float, _Number, Field(gt=0, lt=0.5, allow_inf_nan=False,
                                                    strict=True)] = 0.01


#: a unit's name: short printable text
_UnitName = Annotated[str, Field(min_length=1, max_length=12, pattern=r"^[^\x00-\x1f$]+$")]


class Units(_Frozen):
    """The names of the design's units, for labels only (the model is unit-free: the
    numbers must be consistent in whatever units these name). Energies are force times
    length, moduli force per length squared. The defaults are the examples' and the
    paper's."""

    length: _UnitName = "mm"
    force: _UnitName = "N"


class Design(_Frozen):
    """A complete design: what the studies take as input, and carry in their results."""

    membrane: Membrane
    scales: tuple[ScaleGroup, ...] = ()
    imperfection: Imperfection = Imperfection()
    mesh: Mesh = Mesh()
    contact: Contact = Contact()
    bond: Bond | None = None
    limits: Limits = Limits()
    classification: Classification = Classification()
    units: Units = Units()
    name: str | None = None

    @field_validator("scales", mode="before")
    @classmethod
    def _scales_list(cls, value: Any) -> Any:
        return tuple(value) if isinstance(value, list) else value

    @model_validator(mode="after")
    def _layout_fits(self) -> Design:
        from .model.layout import check_layout  # local: layout depends on this module

        self._magnitudes_in_range()
        if self.bond is not None and not self.scales:
            raise ValueError("a `[bond]` ties scales to the membrane, and the design has no "
                             "scales; remove `[bond]` or add `[[scales]]`")
        # the mesh, estimated before anything is built: every element of the free length
        # (the whole length with a compliant bond) at most max_element_length long
        length = self.membrane.length
        segments = 1 + sum((g.count if g.count is not None else len(g.positions or ()))
                           for g in self.scales)
        estimate = max(length / self.element_length_limit if self.element_length_limit > 0
                       else math.inf,
                       segments * self.mesh.elements_per_segment)
        if not estimate <= self.mesh.max_elements:
            raise ValueError(
                f"the mesh would have about {estimate:.3g} elements (L_m / "
                f"max_element_length = {length:g} / {self.element_length_limit:g}, or "
                f"{segments} free segments of `mesh.elements_per_segment`), more than "
                f"`mesh.max_elements` = {self.mesh.max_elements}; give a longer "
                "`mesh.max_element_length`, or raise `mesh.max_elements` to mesh that finely")
        check_layout(self)
        self._proportions_make_sense()
        return self

    def _proportions_make_sense(self) -> None:
        """Shapes the model's physics covers: a slender membrane (beam theory), scales not
        far thicker than long."""
        m = self.membrane
        if m.length < MIN_SLENDERNESS * m.thickness:
            raise ValueError(
                f"`membrane.thickness` = {m.thickness:g} against `membrane.length` = "
                f"{m.length:g}: the membrane is modelled as a slender beam, which needs "
                f"L_m >= {MIN_SLENDERNESS:g} t_m; a membrane this thick is a block that beam "
                "theory does not describe. Give a thinner or longer membrane")
        for i, group in enumerate(self.scales):
            length = group.scale_starts(m.length)[1]
            if group.thickness > MAX_SCALE_ASPECT * length:
                raise ValueError(
                    f"`scales.{i}.thickness` = {group.thickness:g} is more than "
                    f"{MAX_SCALE_ASPECT:g} times the scale length {length:.4g}: such posts "
                    "meet at their far corners before any bending (the model's contact "
                    "works on plates); give thinner or longer scales")

    def _magnitudes_in_range(self) -> None:
        """The stiffnesses the model multiplies out must be finite and not vanish in
        round-off: checked in plain floats (which overflow to inf, silently) before any
        array is built."""
        m = self.membrane
        # a number squared must stay finite: far inside the 1e308 of double precision
        big, small = 1e150, 1e-150
        def ratio(a: float, b: float) -> float:  # 0 (out of range) where b vanishes
            return a / b if b != 0.0 else 0.0

        terms = {"L_m": m.length, "E A": m.axial_stiffness, "E I": m.bending_stiffness,
                 "E I / L_m^2": ratio(m.bending_stiffness, m.length * m.length)}
        for i, group in enumerate(self.scales):
            terms[f"scales.{i}: E_ct w t"] = group.contact_modulus * m.width * group.thickness
            scale_length = abs(group.scale_starts(m.length)[1])
            terms[f"scales.{i}: c1 E_ct w L (contact force scale)"] = (
                self.contact.c1 * group.contact_modulus * m.width * max(scale_length, small))
        if self.bond is not None:
            b = self.bond
            terms["bond E_b w / h_b"] = ratio(b.modulus_for(m) * m.width, b.thickness_for(m))
            terms["bond G_b w / h_b"] = ratio(b.shear_modulus_for(m) * m.width,
                                              b.thickness_for(m))
        for name, value in terms.items():
            if not (small < abs(value) < big):
                raise ValueError(
                    f"{name} = {value:.3g}: outside the range the model computes in "
                    f"({small:g} to {big:g}); rescale the units (lengths in mm, forces in "
                    "N, moduli in MPa keep the paper's designs near 1)")
        if abs(self.imperfection.curvature_star) > 2.0 * math.pi:
            raise ValueError(
                f"`imperfection.curvature_star` = {self.imperfection.curvature_star:g}: the "
                "stress-free membrane would wind past a closed circle (|kappa*| > 2 pi); "
                "give a smaller imperfection")

    @property
    def element_length_limit(self) -> float:
        """The longest free element, length units."""
        return self.mesh.max_element_length or self.membrane.length / 40.0

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping that :func:`design_from_dict` reads back into the same design."""
        return self.model_dump(mode="json", exclude_none=True)


_FIXES = {
    "greater_than": "give a positive number",
    "greater_than_equal": "give a number at least as large as the bound",
    "less_than": "give a smaller number",
    "less_than_equal": "give a smaller number",
    "finite_number": "give a finite number (not NaN or infinity)",
    "extra_forbidden": "remove it or check its spelling",
    "missing": "add it",
    "literal_error": "use one of the allowed values",
    "int_type": "give a whole number",
    "float_type": "give a number",
    "float_parsing": "give a number",
    "tuple_type": "use an array; for scale groups write [[scales]] (an array of tables)",
    "model_type": "use a table ([name] in TOML)",
    "string_type": "give a text string",
}


def _format_error(error: dict[str, Any]) -> str:
    location = ".".join(str(part) for part in error["loc"]) or "(design)"
    kind = error["type"]
    if kind == "missing":
        return f"`{location}` is missing; add it"
    if kind == "value_error":
        message = str(error["msg"]).removeprefix("Value error, ")
        return f"`{location}`: {message}" if error["loc"] else message
    value = error.get("input")
    if isinstance(value, float) and not math.isfinite(value):
        return f"`{location}` = {value!r}: not a finite number; give a finite number"
    fix = _FIXES.get(kind, "fix the value")
    if kind == "extra_forbidden":
        return f"unknown key `{location}` (value {value!r}); {fix}"
    return f"`{location}` = {value!r}: {error['msg'].lower()}; {fix}"


def design_from_dict(data: dict[str, Any], source: str = "design") -> Design:
    """Validate a mapping (as read from TOML) into a :class:`Design`.

    Raises
    ------
    DesignError
        With one line per problem, each naming the key, the value and the fix.
    """
    try:
        return Design.model_validate(data)
    except ValidationError as exc:
        lines = [_format_error(error) for error in exc.errors()]
        raise DesignError(f"{source}: invalid design\n  - " + "\n  - ".join(lines)) from None


#: the largest design (or sweep) file read, bytes: a design is a few hundred
MAX_FILE_BYTES = 1_000_000


def read_toml(path: str | Path, what: str = "design") -> dict[str, Any]:
    """A TOML file as a mapping, read safely: a regular file only (not a FIFO or a device,
    which could block or never end), at most :data:`MAX_FILE_BYTES`, UTF-8, nested no
    deeper than Python's parser can follow.

    Raises
    ------
    DesignError
        Naming the file and what is wrong with it.
    """
    path = Path(path)
    try:
        if not path.is_file():
            kind = ("a folder" if path.is_dir() else "not a regular file" if path.exists()
                    else "missing")
            raise DesignError(f"{path}: cannot read the {what} file ({kind})")
        with path.open("rb") as handle:
            raw = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise DesignError(f"{path}: cannot read the {what} file ({exc.strerror})") from None
    if len(raw) > MAX_FILE_BYTES:
        raise DesignError(f"{path}: more than {MAX_FILE_BYTES:,} bytes; a {what} file is a "
                          "few hundred (is this the right file?)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DesignError(f"{path}: not UTF-8 text (byte {exc.start}); save the {what} file "
                          "as UTF-8") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError(f"{path}: not valid TOML ({exc})") from None
    except RecursionError:
        raise DesignError(f"{path}: arrays or tables nested too deep to read; a {what} "
                          "file nests two or three levels") from None


def load_design(path: str | Path) -> Design:
    """Read and validate a TOML design file (:func:`read_toml`).

    Raises
    ------
    DesignError
        If the file is missing, unreadable, too large, not UTF-8, not valid TOML, or
        describes an invalid design.
    """
    path = Path(path)
    data = read_toml(path)
    data.setdefault("name", path.stem)
    try:
        return design_from_dict(data, source=str(path))
    except RecursionError:
        raise DesignError(f"{path}: values nested too deep to validate") from None

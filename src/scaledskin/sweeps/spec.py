"""A sweep file: a base design, the parameters to vary, and the study to run on each.

::

    [base]                      # a design, as in a design file (or: base = "design.toml")
    membrane = { length = 1.0, thickness = 0.028, width = 0.2, modulus = 1.0 }
    scales = [{ face = "both", count = 3, thickness = 0.04, gap = 0.05, contact_modulus = 666.7 }]
    [vary]                      # the grid is the product of these
    t_star = [0.02, 0.04, 0.06]
    d_star = { from = 0.03, to = 0.08, num = 6 }      # linear; log = true for geometric
    count = [3, 5]
    [vary.zip]                  # optional: lists of equal length varied together (one axis)
    thickness = [0.02, 0.04]
    contact_modulus = [100.0, 600.0]
    [study]
    kind = "landscape"          # or "compress" with to_star = ..., steps = ...,
                                # or "bend" with kappa_star = ... (final kappa L_m), steps = ...
    end_shortening_star = 0.1

A parameter is one of :data:`PARAMETERS` (the normalised ``t_star = t / L_m`` and ``d_star =
d / L_m`` among them) or a dotted key of the design (``membrane.thickness``,
``imperfection.curvature_star``, ``scales.thickness`` for every scale group). Everything is
checked before anything runs: unknown keys, empty ranges, a base design that cannot be
built. A grid point whose design cannot be built (a gap that leaves no room for the
scales, say) is not an error of the file: it becomes a :class:`Point` with its ``error``,
recorded as ``invalid``.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..design import Design, DesignError, design_from_dict, load_design, read_toml
from ..studies.bend import MAX_TURN

__all__ = ["PARAMETERS", "Point", "StudySpec", "SweepError", "SweepSpec", "design_id",
           "load_sweep", "sweep_from_dict"]


class SweepError(ValueError):
    """A sweep file that cannot run; the message names the key and the fix."""


def _every_group(key: str, scale: Callable[[dict], float] | None = None):
    """Set ``key`` of every scale group, the value times ``scale(design)`` (a length)."""

    def apply(design: dict, value) -> None:
        groups = design.get("scales") or []
        if not groups:
            raise SweepError(f"varies the scales' `{key}`, but the base design has no scales")
        factor = scale(design) if scale else 1.0
        for group in groups:
            group[key] = value * factor if scale else value

    return apply


def _membrane_length(design: dict) -> float:
    return float(design["membrane"]["length"])


def _set(path: tuple[str, ...]):
    def apply(design: dict, value) -> None:
        node = design
        for part in path[:-1]:
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise SweepError(f"`{'.'.join(path)}`: `{part}` is not a table of the design")
        node[path[-1]] = value

    return apply


#: the named parameters: how each changes the design (a plain mapping, as read from TOML)
PARAMETERS: dict[str, Callable[[dict, Any], None]] = {
    "t_star": _every_group("thickness", _membrane_length),
    "d_star": _every_group("gap", _membrane_length),
    "count": _every_group("count"),
    "face": _every_group("face"),
    "thickness": _every_group("thickness"),
    "gap": _every_group("gap"),
    "contact_modulus": _every_group("contact_modulus"),
    "curvature_star": _set(("imperfection", "curvature_star")),
    "membrane_thickness": _set(("membrane", "thickness")),
    "membrane_modulus": _set(("membrane", "modulus")),
    "slant": _every_group("slant"),
}

_DESIGN_TABLES = ("membrane", "imperfection", "mesh", "contact", "bond", "scales")

#: the design field each named parameter sets (two names for one field cannot vary together)
_TARGETS = {"t_star": "scales.thickness", "d_star": "scales.gap", "count": "scales.count",
            "face": "scales.face", "thickness": "scales.thickness", "gap": "scales.gap",
            "contact_modulus": "scales.contact_modulus",
            "curvature_star": "imperfection.curvature_star",
            "membrane_thickness": "membrane.thickness", "membrane_modulus": "membrane.modulus",
            "slant": "scales.slant"}
#: applied after the others: they scale with the membrane length, which may vary too
_NORMALISED = ("t_star", "d_star")
_FACES = ("top", "bottom", "both")
WHOLE_PARAMETERS = ("count", "mesh.elements_per_segment", "scales.count")
#: the most designs a sweep may hold
MAX_POINTS = 1_000_000


def _target(name: str) -> str:
    return _TARGETS.get(name, name)


def _checked(name: str, value):
    """A value of parameter ``name``, its type checked (whole numbers may be written 3.0)."""
    if name in ("face", "scales.face"):
        if value not in _FACES:
            raise SweepError(f"[vary] `{name}` = {value!r}: use one of {', '.join(_FACES)}")
        return value
    if name in _TARGETS or name in WHOLE_PARAMETERS:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise SweepError(f"[vary] `{name}` = {value!r}: give a number")
        if not math.isfinite(value):
            raise SweepError(f"[vary] `{name}` = {value!r}: give finite numbers")
        if name in WHOLE_PARAMETERS:
            if value != int(value):
                raise SweepError(f"[vary] `{name}` = {value!r}: give a whole number")
            return int(value)
    return value


def _applier(name: str) -> Callable[[dict, Any], None]:
    if name in PARAMETERS:
        return PARAMETERS[name]
    parts = tuple(name.split("."))
    if len(parts) == 2 and parts[0] in _DESIGN_TABLES:
        if parts[0] == "scales":
            return _every_group(parts[1])
        return _set(parts)
    known = ", ".join(PARAMETERS)
    raise SweepError(f"unknown parameter `{name}` in [vary]; use one of {known}, or a dotted "
                     f"design key such as `membrane.thickness` or `scales.thickness`")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _Range(_Strict):
    start: float = Field(alias="from")
    stop: float = Field(alias="to")
    num: Annotated[int, Field(ge=1, le=100_000)] | None = None
    log: bool = False


def _values(name: str, raw: Any) -> list:
    """The list of values of one parameter from a list or a ``{from, to, num}`` table."""
    if isinstance(raw, list):
        if not raw:
            raise SweepError(f"[vary] `{name}` is an empty list; give at least one value")
        for value in raw:
            if isinstance(value, float) and not math.isfinite(value):
                raise SweepError(f"[vary] `{name}` = {value!r}: give finite numbers")
            if isinstance(value, list | dict):
                raise SweepError(f"[vary] `{name}`: a list of plain values, not {value!r}")
        return [_checked(name, v) for v in raw]
    if isinstance(raw, dict):
        try:
            spec = _Range.model_validate(raw)
        except ValidationError as exc:
            problems = "; ".join(f"`{'.'.join(map(str, e['loc'])) or name}`: {e['msg']}"
                                 for e in exc.errors())
            raise SweepError(f"[vary] `{name}`: a range is {{from = .., to = .., num = ..}} "
                             f"(log = true for geometric); {problems}") from None
        if not (math.isfinite(spec.start) and math.isfinite(spec.stop)):
            raise SweepError(f"[vary] `{name}`: `from` and `to` must be finite")
        if spec.num is None:  # whole numbers, step one
            if spec.start != int(spec.start) or spec.stop != int(spec.stop) or spec.log:
                raise SweepError(f"[vary] `{name}`: give `num` (a range without it counts "
                                 "whole numbers from `from` to `to`)")
            if spec.stop < spec.start:
                raise SweepError(f"[vary] `{name}`: `to` = {spec.stop:g} lies below `from` = "
                                 f"{spec.start:g}; the range is empty")
            return [_checked(name, v) for v in range(int(spec.start), int(spec.stop) + 1)]
        if spec.log:
            if spec.start <= 0 or spec.stop <= 0:
                raise SweepError(f"[vary] `{name}`: a log range needs positive `from` and `to`")
            values = np.geomspace(spec.start, spec.stop, spec.num)
        else:
            values = np.linspace(spec.start, spec.stop, spec.num)
        return [_checked(name, float(v)) for v in values]
    raise SweepError(f"[vary] `{name}` = {raw!r}: give a list of values or a range "
                     "{from = .., to = .., num = ..}")


class StudySpec(_Strict):
    """The study run on every design of a sweep, with its settings.

    ``landscape``: ``end_shortening_star`` (``delta_L / L_m`` held), ``steps`` (probe steps),
    ``reach``. ``compress``: ``to_star`` (final ``delta_L / L_m``), ``steps``. ``bend``:
    ``kappa_star`` (the final mean curvature times ``L_m``, signed: positive puts the top
    face on the intrados), ``steps``, and ``periodic = true`` to bend the endless chain a
    design is a stretch of by its periodic cell (``bend(..., periodic=True)``; the rows'
    curvatures stay times ``L_m``)."""

    kind: Literal["landscape", "compress", "bend"]
    end_shortening_star: Annotated[float, Field(gt=0, lt=0.5)] | None = None
    to_star: Annotated[float, Field(gt=0, lt=0.9)] | None = None
    kappa_star: Annotated[float, Field(ge=-MAX_TURN, le=MAX_TURN)] | None = None
    steps: Annotated[int, Field(ge=1, le=100_000)] | None = None
    reach: Annotated[float, Field(gt=1.0, le=3.0)] | None = None
    periodic: bool | None = None

    def resolved(self) -> StudySpec:
        """The same study with every default written out (what the design id hashes)."""
        if self.kind == "bend":
            if (self.to_star, self.end_shortening_star, self.reach) != (None, None, None):
                raise SweepError("[study] kind = \"bend\" takes `kappa_star` and `steps` only "
                                 "(and `periodic`)")
            if not self.kappa_star:
                raise SweepError("[study] kind = \"bend\" needs a non-zero `kappa_star` (the "
                                 "final mean curvature times L_m)")
            return StudySpec(kind="bend", kappa_star=self.kappa_star, steps=self.steps or 100,
                             periodic=True if self.periodic else None)
        if self.periodic is not None:
            raise SweepError(f"[study] `periodic` belongs to kind = \"bend\", not "
                             f"{self.kind!r}")
        if self.kappa_star is not None:
            raise SweepError(f"[study] `kappa_star` belongs to kind = \"bend\", not "
                             f"{self.kind!r}")
        if self.kind == "landscape":
            if self.to_star is not None:
                raise SweepError("[study] `to_star` belongs to kind = \"compress\"; a landscape "
                                 "holds `end_shortening_star`")
            return StudySpec(kind="landscape", end_shortening_star=self.end_shortening_star or 0.1,
                             steps=self.steps or 120, reach=self.reach or 1.4)
        if self.end_shortening_star is not None or self.reach is not None:
            raise SweepError("[study] kind = \"compress\" takes `to_star` and `steps` only")
        if self.to_star is None:
            raise SweepError("[study] kind = \"compress\" needs `to_star` (final delta_L / L_m)")
        return StudySpec(kind="compress", to_star=self.to_star, steps=self.steps or 100)

    def to_dict(self) -> dict:
        return self.model_dump(exclude_none=True)


def design_id(design: Design, study: StudySpec) -> str:
    """Content hash of everything a design's result depends on: the complete design (its
    name and units aside, labels, and ``mesh.max_elements``, a guard) and the study with its
    settings. 16 hex digits of SHA-256 over
    canonical JSON; the software version is recorded beside the result, not hashed."""
    data = {k: v for k, v in design.to_dict().items() if k not in ("name", "units")}
    # a guard, not physics: the same design meshed the same way under a higher ceiling
    data["mesh"] = {k: v for k, v in data.get("mesh", {}).items() if k != "max_elements"}
    content = {"design": data, "study": study.to_dict()}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Point:
    """One design of the grid: its parameter values, its design (or why it cannot be
    built) and its id."""

    params: dict
    design: Design | None
    error: str | None
    id: str


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: base design (a plain mapping), axes, study."""

    base: dict
    axes: tuple[tuple[tuple[str, ...], tuple[tuple, ...]], ...]
    study: StudySpec
    name: str = "sweep"

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(name for names, _ in self.axes for name in names)

    def __len__(self) -> int:
        return math.prod(len(values) for _, values in self.axes)

    def points(self) -> list[Point]:
        """Every design of the grid, in order (the last axis varies fastest)."""
        points = []
        for combo in itertools.product(*(values for _, values in self.axes)):
            params = {}
            for (names, _), values in zip(self.axes, combo, strict=True):
                params.update(zip(names, values, strict=True))
            points.append(self.point(params))
        return points

    def point(self, params: dict) -> Point:
        """The design at ``params`` (parameter name to value)."""
        data = copy.deepcopy(self.base)
        label = ", ".join(f"{k}={_label(v)}" for k, v in params.items())
        data["name"] = f"{self.name}: {label}" if label else self.name
        for name in sorted(params, key=lambda n: n in _NORMALISED):  # t*, d* last
            _applier(name)(data, params[name])
        try:
            design = design_from_dict(data, source=label or "design")
        except DesignError as exc:
            text = json.dumps({"params": params, "base": self.base,
                               "study": self.study.to_dict()}, sort_keys=True, default=str)
            return Point(dict(params), None, str(exc), "invalid-" + hashlib.sha256(
                text.encode()).hexdigest()[:8])
        return Point(dict(params), design, None, design_id(design, self.study))


def _label(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def sweep_from_dict(data: dict, source: str = "sweep", root: Path | None = None) -> SweepSpec:
    """Validate a sweep mapping (as read from TOML); ``root``: folder of relative paths."""
    data = dict(data)
    unknown = set(data) - {"base", "vary", "study", "name"}
    if unknown:
        raise SweepError(f"{source}: unknown key(s) {sorted(unknown)}; a sweep file has "
                         "[base] (or base = \"design.toml\"), [vary], [study] and `name`")
    for key in ("base", "vary", "study"):
        if key not in data:
            raise SweepError(f"{source}: [{key}] is missing; add it")
    base = data["base"]
    if isinstance(base, str):
        path = Path(base) if root is None or Path(base).is_absolute() else root / base
        try:
            base = load_design(path).to_dict()
        except DesignError as exc:
            raise SweepError(f"{source}: the base design: {exc}") from None
    elif isinstance(base, dict):
        try:
            base = design_from_dict(base, source=f"{source} [base]").to_dict()
        except DesignError as exc:
            raise SweepError(str(exc)) from None
    else:
        raise SweepError(f"{source}: `base` is a table (a design) or a design file's path")
    vary = data["vary"]
    if not isinstance(vary, dict) or not vary:
        raise SweepError(f"{source}: [vary] must name at least one parameter")
    vary = _flatten(vary)
    axes = []
    zips = vary.get("zip", [])
    for key, raw in vary.items():
        if key == "zip":
            continue
        _applier(key)
        axes.append(((key,), tuple((v,) for v in _values(key, raw))))
    for group in zips if isinstance(zips, list) else [zips]:
        if not isinstance(group, dict) or not group:
            raise SweepError(f"{source}: [vary.zip] is a table of equal-length lists")
        names = tuple(group)
        columns = [_values(name, group[name]) for name in names]
        for name in names:
            _applier(name)
        if len({len(c) for c in columns}) != 1:
            sizes = ", ".join(f"{n}: {len(c)}" for n, c in zip(names, columns, strict=True))
            raise SweepError(f"{source}: [vary.zip] lists differ in length ({sizes})")
        axes.append((names, tuple(zip(*columns, strict=True))))
    seen = [n for names, _ in axes for n in names]
    if len(seen) != len(set(seen)):
        raise SweepError(f"{source}: a parameter is varied twice ({seen})")
    fields = {}
    for name in seen:
        other = fields.setdefault(_target(name), name)
        if other != name:
            raise SweepError(f"{source}: `{other}` and `{name}` both set `{_target(name)}`; "
                             "vary one of them")
    size = math.prod(len(values) for _, values in axes)
    if size > MAX_POINTS:
        raise SweepError(f"{source}: the grid holds {size:,} designs, more than "
                         f"{MAX_POINTS:,}; split the sweep")
    if not isinstance(data["study"], dict):
        raise SweepError(f"{source}: [study] must be a table")
    try:
        study = StudySpec.model_validate(data["study"]).resolved()
    except ValidationError as exc:
        problems = "; ".join(f"`{'.'.join(map(str, e['loc']))}`: {e['msg']}"
                             for e in exc.errors())
        raise SweepError(f"{source}: [study] {problems}") from None
    name = data.get("name", Path(source).stem if source != "sweep" else "sweep")
    if not isinstance(name, str):
        raise SweepError(f"{source}: `name` must be a string")
    spec = SweepSpec(base=base, axes=tuple(axes), study=study, name=name)
    # a value that cannot touch the base (t_star without scales, a text for a length)
    # fails here, before anything runs
    for names, values in spec.axes:
        for combo in values:
            for key, value in zip(names, combo, strict=True):
                try:
                    _applier(key)(copy.deepcopy(base), value)
                except TypeError as exc:
                    raise SweepError(f"{source}: [vary] `{key}` = {value!r}: {exc}") from None
    return spec


def _flatten(vary: dict) -> dict:
    """``[vary]`` with TOML's nested tables (``mesh.elements_per_segment = [...]`` reads as
    ``{"mesh": {"elements_per_segment": [...]}}``) as dotted names; a range table
    ``{from, to, num, log}`` and ``zip`` stay as they are."""
    out = {}
    for key, raw in vary.items():
        if key != "zip" and isinstance(raw, dict) and key in _DESIGN_TABLES and not (
                set(raw) & {"from", "to", "num", "log"}):
            for sub, value in raw.items():
                out[f"{key}.{sub}"] = value
        else:
            out[key] = raw
    return out


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a TOML sweep file.

    Raises
    ------
    SweepError
        The file cannot be read, is not TOML, or describes a sweep that cannot run.
    """
    return read_spec(path, "sweep", sweep_from_dict)


def read_spec(path: str | Path, what: str, parse):
    """A sweep or search file: read safely (:func:`~scaledskin.design.read_toml`), named
    after the file unless it names itself, then ``parse(data, source=, root=)``."""
    path = Path(path)
    try:
        data = read_toml(path, what)
    except DesignError as exc:
        raise SweepError(str(exc)) from None
    data.setdefault("name", path.stem)
    return parse(data, source=str(path), root=path.parent)

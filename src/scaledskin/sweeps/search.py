"""A search for the design with the largest mode II stability margin.

A search file::

    name = "best-mode-II"
    base = "base.toml"                  # or a [base] table, as in a sweep file
    [search]                            # the space: ranges, whole-number ranges, choices
    t_star = { from = 0.02, to = 0.09 }
    d_star = { from = 0.02, to = 0.08 }
    count = { from = 2, to = 6, integer = true }
    face = ["both", "top"]
    [constraints]
    min_coverage = 0.8                  # fraction of L_m under scales
    [study]
    kind = "landscape"
    [optimizer]
    trials = 60                         # designs this run evaluates (the store's seed it)
    batch = 4                           # designs computed at once (default: the workers)
    seed = 0

The optimiser is Optuna's TPE sampler (ask and tell), maximising the **margin**: mode II's
energy barrier (``U0`` units) where it is stable, else a penalty that orders the failures
(:data:`PENALTY`: unstable above no mode II above jammed above a failed computation),
graded within a tier by how near the design is to the next (:func:`margin`).
Designs that break a constraint are told their penalty without being computed. Every
computed design goes into the store like a sweep's, by the same id, so a design the store
already holds is never computed again, and the store's earlier designs inside the space (a
sweep's, an earlier search's) seed the sampler: a killed search run again loses no computed
design, though its sampler does not retrace the stopped run's exact sequence.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..model.layout import coverage
from .run import commit, tasks_of
from .spec import WHOLE_PARAMETERS, SweepError, SweepSpec, _applier, read_spec, sweep_from_dict
from .store import open_store
from .workers import make_backend

__all__ = ["PENALTY", "SearchResult", "SearchSpec", "load_search", "margin", "search"]

#: the margin of a design whose mode II is not stable, by verdict
PENALTY = {"unstable": -1.0, "no II": -1.5, "jammed": -2.0, "failed": -3.0,
           "constraint": -4.0}

#: asks of the sampler per trial of the budget, at most (designs off the constraints
#: are told their penalty without counting as trials)
MAX_ASKS = 20


def margin(row: dict) -> float:
    """The objective of one row: the mode II barrier when stable, else its tier of
    :data:`PENALTY`, graded within the tier by how far the design is from doing better,
    so that the sampler learns from every trial (a flat -1 for every unstable design left
    it blind on a family without a stable mode II):

    - ``unstable``: ``-1 - 0.5 |lambda| / (1 + |lambda|)`` with ``lambda`` mode II's
      lowest eigenvalue of the scaled free tangent (``ii_lowest_eigenvalue``; near 0: nearly
      stable), in (-1.5, -1];
    - ``jammed``: ``-2 + 0.5 r``, ``r`` the fraction of the way to the mirrored mode I the
      probe got before it jammed (``jam_reach``), in [-2, -1.5);
    - ``no II``, ``failed`` and rows without those columns: the tier's value.
    """
    if row.get("status") not in ("converged", "jammed"):
        return PENALTY["failed"]
    verdict = row.get("ii_verdict") or "failed"
    if verdict == "stable" and row.get("ii_barrier") is not None:
        return float(row["ii_barrier"])
    base = PENALTY.get(verdict, PENALTY["failed"])
    lowest, reach = row.get("ii_lowest_eigenvalue"), row.get("jam_reach")
    if verdict == "unstable" and lowest is not None and math.isfinite(lowest):
        return base - 0.5 * abs(lowest) / (1.0 + abs(lowest))
    if verdict == "jammed" and reach is not None and math.isfinite(reach):
        return base + 0.5 * min(max(float(reach), 0.0), 1.0 - 1e-9)
    return base


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _Bound(_Strict):
    start: float = Field(alias="from")
    stop: float = Field(alias="to")
    integer: bool = False
    log: bool = False


class _Constraints(_Strict):
    min_coverage: float = Field(0.0, ge=0.0, le=1.0)
    max_coverage: float = Field(1.0, ge=0.0, le=1.0)


class _Optimizer(_Strict):
    trials: int = Field(60, ge=1, le=100_000)
    batch: int | None = Field(None, ge=1, le=1024)
    seed: int = 0


@dataclass(frozen=True)
class SearchSpec:
    """A validated search: the design space, constraints, study and optimiser settings."""

    sweep: SweepSpec  # the base design and the study (no axes)
    space: dict[str, Any]  # name -> _Bound or a tuple of choices
    constraints: _Constraints
    optimizer: _Optimizer

    @property
    def name(self) -> str:
        return self.sweep.name

    def contains(self, params: dict) -> bool:
        """Whether stored parameters lie in this space (same names, values inside)."""
        if set(params) != set(self.space):
            return False
        for name, dim in self.space.items():
            value = params[name]
            if isinstance(dim, tuple):
                if value not in dim:
                    return False
            elif not (isinstance(value, int | float) and dim.start <= value <= dim.stop
                      and (not dim.integer or value == int(value))):
                return False
        return True


def search_from_dict(data: dict, source: str = "search", root: Path | None = None) -> SearchSpec:
    """Validate a search mapping (as read from TOML)."""
    data = dict(data)
    unknown = set(data) - {"base", "search", "constraints", "study", "optimizer", "name"}
    if unknown:
        raise SweepError(f"{source}: unknown key(s) {sorted(unknown)}; a search file has "
                         "[base], [search], [constraints], [study], [optimizer] and `name`")
    if not isinstance(data.get("search"), dict) or not data["search"]:
        raise SweepError(f"{source}: [search] must name at least one parameter and its range")
    space: dict[str, Any] = {}
    for name, raw in data["search"].items():
        _applier(name)
        if isinstance(raw, list):
            if not raw:
                raise SweepError(f"{source}: [search] `{name}` is an empty list of choices")
            space[name] = tuple(raw)
            continue
        if not isinstance(raw, dict):
            raise SweepError(f"{source}: [search] `{name}` = {raw!r}: give a range "
                             "{from = .., to = ..} or a list of choices")
        try:
            bound = _Bound.model_validate(raw)
        except ValidationError as exc:
            problems = "; ".join(f"`{'.'.join(map(str, e['loc']))}`: {e['msg']}"
                                 for e in exc.errors())
            raise SweepError(f"{source}: [search] `{name}`: {problems}") from None
        if not (math.isfinite(bound.start) and math.isfinite(bound.stop)
                and bound.start < bound.stop):
            raise SweepError(f"{source}: [search] `{name}`: need finite `from` < `to`")
        if bound.log and bound.start <= 0:
            raise SweepError(f"{source}: [search] `{name}`: a log range needs `from` > 0")
        if name in WHOLE_PARAMETERS and not bound.integer:
            raise SweepError(f"{source}: [search] `{name}` is a whole number: add "
                             "`integer = true` to its range")
        if bound.integer and (bound.start != int(bound.start) or bound.stop != int(bound.stop)):
            raise SweepError(f"{source}: [search] `{name}`: an integer range needs whole "
                             "`from` and `to`")
        space[name] = bound
    # the base design and the study, validated as a sweep's with one point per dimension
    first = {n: (d[0] if isinstance(d, tuple) else
                 (int(d.start) if d.integer else d.start)) for n, d in space.items()}
    sweep = sweep_from_dict({"base": data.get("base"), "study": data.get("study"),
                             "name": data.get("name", "search"),
                             "vary": {n: [v] for n, v in first.items()}},
                            source=source, root=root)
    try:
        constraints = _Constraints.model_validate(data.get("constraints", {}))
        optimizer = _Optimizer.model_validate(data.get("optimizer", {}))
    except ValidationError as exc:
        problems = "; ".join(f"`{'.'.join(map(str, e['loc']))}`: {e['msg']}"
                             for e in exc.errors())
        raise SweepError(f"{source}: [constraints] / [optimizer]: {problems}") from None
    if sweep.study.kind != "landscape":
        raise SweepError(f"{source}: [study] kind = \"{sweep.study.kind}\": the search "
                         "maximises mode II's margin, which needs kind = \"landscape\"")
    return SearchSpec(SweepSpec(sweep.base, (), sweep.study, sweep.name), space, constraints,
                      optimizer)


def load_search(path: str | Path) -> SearchSpec:
    """Read and validate a TOML search file (raises :class:`~.spec.SweepError`)."""
    return read_spec(path, "search", search_from_dict)


@dataclass(frozen=True)
class SearchResult:
    """The evaluated designs of a search that meet its constraints, best first:
    ``(margin, id, params, row)``; ``computed`` now, ``reused`` from the store."""

    ranked: tuple[tuple[float, str, dict, dict], ...]
    computed: int
    reused: int

    @property
    def best(self):
        return self.ranked[0] if self.ranked else None


def _distributions(space):
    import optuna

    out = {}
    for name, dim in space.items():
        if isinstance(dim, tuple):
            out[name] = optuna.distributions.CategoricalDistribution(dim)
        elif dim.integer:
            out[name] = optuna.distributions.IntDistribution(int(dim.start), int(dim.stop),
                                                             log=dim.log)
        else:
            out[name] = optuna.distributions.FloatDistribution(dim.start, dim.stop, log=dim.log)
    return out


def search(spec: SearchSpec, store: str | Path, workers: int | None = None,
           scheduler: str | None = None,
           progress: Callable[[int, int, float], None] | None = None) -> SearchResult:
    """Look for the largest mode II margin (see the module docstring).

    Parameters
    ----------
    spec : SearchSpec
    store : str or Path
        The store file (created if missing); the search's designs are committed there.
    workers, scheduler
        As for :func:`~.run.sweep`.
    progress : callable, optional
        Called with ``(trials done, trials in all, best margin so far)`` after each batch.
    """
    try:
        import optuna
    except ImportError:
        raise RuntimeError("the search needs Optuna: pip install 'scaledskin[sweep]'") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    distributions = _distributions(spec.space)
    sampler = optuna.samplers.TPESampler(seed=spec.optimizer.seed, multivariate=True,
                                         n_startup_trials=min(10, spec.optimizer.trials))
    study = optuna.create_study(direction="maximize", sampler=sampler)
    wanted = spec.sweep.study.to_dict()
    limits = spec.constraints

    def penalty_of(cover: float) -> float | None:
        """The constraint's penalty (graded by the shortfall), None when it holds."""
        if limits.min_coverage <= cover <= limits.max_coverage:
            return None
        return PENALTY["constraint"] - max(limits.min_coverage - cover,
                                           cover - limits.max_coverage)

    evaluated: dict[str, tuple[float, dict, dict]] = {}  # feasible designs only
    computed = asked = 0
    with open_store(store, create=True) as db, db.lock():
        for entry in db.entries():  # the store's designs in this space seed the sampler
            params = entry.row.get("params", {})
            if entry.study != wanted or not spec.contains(params) or entry.id in evaluated:
                continue
            over = penalty_of(entry.row.get("coverage", 0.0))
            value = margin(entry.row) if over is None else over
            study.add_trial(optuna.trial.create_trial(
                params=params, distributions=distributions, value=value))
            if over is None:
                evaluated[entry.id] = (value, params, entry.row)
        reused = len(evaluated)
        budget = spec.optimizer.trials
        backend = make_backend(workers, scheduler)
        batch = spec.optimizer.batch or max(1, getattr(backend, "cores", None) or getattr(
            backend, "workers", 1))
        trials_done = 0
        try:
            # a trial is a feasible design evaluated by this run (computed, or found in the
            # store); designs that break a constraint are told their penalty without
            # counting, up to MAX_ASKS times the budget
            while trials_done < budget and asked < MAX_ASKS * budget:
                size = min(batch, budget - trials_done)
                with np.errstate(under="ignore"):  # TPE's densities underflow, harmlessly
                    trials = [study.ask(distributions) for _ in range(size)]
                asked += size
                points = [spec.sweep.point(dict(t.params)) for t in trials]
                values: dict[int, float] = {}
                to_run = []
                for k, point in enumerate(points):
                    if point.design is None:
                        values[k] = PENALTY["failed"]
                        continue
                    over = penalty_of(coverage(point.design))
                    if over is not None:
                        values[k] = over
                        continue
                    trials_done += 1
                    if point.id in evaluated:
                        values[k] = evaluated[point.id][0]
                    elif point.id in db:
                        row = db.entry(point.id).row
                        values[k] = margin(row)
                        evaluated[point.id] = (values[k], point.params, row)
                        reused += 1
                    else:
                        to_run.append(k)
                tasks = tasks_of([points[k] for k in to_run], wanted, set())
                by_id = {t.id: t for t in tasks}
                rows = {}
                for record in (backend.run(tasks) if tasks else ()):
                    if not commit(db, record, by_id[record.id].design_json, wanted):
                        raise KeyboardInterrupt  # a study stopped by Ctrl-C
                    rows[record.id] = record.row
                    computed += 1
                for k in to_run:
                    row = rows[points[k].id]
                    values[k] = margin(row)
                    evaluated[points[k].id] = (values[k], points[k].params, row)
                for k, trial in enumerate(trials):  # told in the order asked: reproducible
                    study.tell(trial, values[k])
                if progress:
                    progress(trials_done, budget, max(v for v, _, _ in evaluated.values())
                             if evaluated else float("nan"))
        finally:
            backend.close()
    ranked = sorted(((v, i, p, r) for i, (v, p, r) in evaluated.items()),
                    key=lambda item: (-item[0], item[1]))
    return SearchResult(tuple(ranked), computed, reused)

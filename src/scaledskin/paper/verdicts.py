"""Each finding of the paper as a claim in code: a small function that takes the tool's
results and says whether they show what the paper states (``docs/paper_findings.md``),
and if not, which part fails.

The functions read only what a study returns (modes, jams, contacts, verdicts), so the
tests give them hand-made landscapes that must pass and must fail. Every number that
decides is a tolerance of :mod:`.tolerances`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..studies.landscape import LandscapeResult, Mode

__all__ = ["Verdict", "p6_bare_landscape", "p7_one_face", "p8_jams_around_ie",
           "p9_stable_mode_ii", "p10_thickness", "p11_tuning"]


@dataclass(frozen=True)
class Verdict:
    """Whether the results show the paper's claim; ``why``: the parts that fail (empty
    when agreed)."""

    agreed: bool
    why: str = ""

    @classmethod
    def of(cls, failures: list[str]) -> Verdict:
        return cls(not failures, "; ".join(failures))


def _modes(result: LandscapeResult, kind: str) -> list[Mode]:
    return [m for m in result.modes if m.kind == kind]


def _central_ii(result: LandscapeResult) -> Mode | None:
    modes = _modes(result, "II")
    return min(modes, key=lambda m: abs(m.delta_T_star)) if modes else None


def _outcome(result: LandscapeResult) -> str | None:
    """``None`` where the probe reached the mirrored mode I, else why not."""
    if result.jammed:
        return "jammed"
    if not result.reached_mirror:
        return f"the probe stopped ({result.status})"
    return None


def p6_bare_landscape(result: LandscapeResult, tol: Mapping[str, float]) -> Verdict:
    """P6, figure 5: two stable mirrored mode I, an unstable mode II at ``delta_T* = 0``."""
    ones, two = _modes(result, "I"), _central_ii(result)
    failures = []
    if len(ones) != 2 or not all(m.stable for m in ones):
        failures.append(f"mode I: {len(ones)} found, stable {[m.stable for m in ones]}")
    elif np.sign(ones[0].delta_T_star) == np.sign(ones[1].delta_T_star):
        failures.append("the two mode I are on one side")
    if two is None or two.stable or abs(two.delta_T_star) >= tol["P6"]:
        failures.append("no unstable mode II at 0" if two is None or two.stable else
                        f"mode II at {two.delta_T_star:+.4f}, not at 0")
    return Verdict.of(failures)


def p7_one_face(results: Mapping[int, LandscapeResult], tol: Mapping[str, float]) -> Verdict:
    """P7, figure 6 (results by ``N_s``: 3, 5, 6): ``N_s = 3`` never touches (stiffer
    only); 5 and 6: the energy rises on the intrados side, mode II shifts toward it and
    stays unstable, Ie is lower than Ii and more stable (a higher barrier)."""
    failures = []
    three = results.get(3)
    if three is None or _outcome(three) or not len(three.n_contacts):
        failures.append(f"N_s=3: {_outcome(three) if three is not None else 'missing'}")
    elif int(np.max(three.n_contacts)) > 0:
        failures.append("N_s=3 touches")
    for n in sorted(k for k in results if k != 3):
        r = results[n]
        stopped = _outcome(r)
        ie, ii, two = _modes(r, "Ie"), _modes(r, "Ii"), _central_ii(r)
        if stopped or not ie or not ii or two is None:
            failures.append(f"N_s={n}: {stopped or 'Ie, Ii or II not found'}")
            continue
        ie, ii = ie[0], ii[0]
        side = np.sign(ii.delta_T_star)  # the intrados side of delta_T*
        if not ii.U_star > ie.U_star + tol["P7_energy"]:
            failures.append(f"N_s={n}: no energy rise on the intrados side (U* Ie "
                            f"{ie.U_star:.3f}, Ii {ii.U_star:.3f})")
        if not two.delta_T_star * side > tol["P7_shift"]:
            failures.append(f"N_s={n}: II not shifted toward the intrados "
                            f"({two.delta_T_star:+.4f})")
        if two.stable:
            failures.append(f"N_s={n}: II stable")
        barrier_ie = min(ie.barriers.values(), default=float("nan"))
        barrier_ii = min(ii.barriers.values(), default=float("nan"))
        if not (ie.stable and (not ii.stable or barrier_ie > barrier_ii)):
            failures.append(f"N_s={n}: Ie not more stable than Ii (barriers {barrier_ie:.3f}"
                            f" vs {barrier_ii:.3f})")
    return Verdict.of(failures)


def p8_jams_around_ie(results: Mapping[int, LandscapeResult],
                      tol: Mapping[str, float]) -> Verdict:
    """P8, figure 7b (results by ``N_s``): the stiffest design (the highest ``U*`` at its
    mode Ie) is jammed around Ie (its probe stops on Ie's side of ``delta_T* = 0``, short
    of mode II) and the others are not."""
    if not results:
        return Verdict(False, "no design")
    stiffness = {n: max((m.U_star for m in _modes(r, "Ie")), default=-np.inf)
                 for n, r in results.items()}
    stiffest = max(stiffness, key=stiffness.get)
    r = results[stiffest]
    failures = []
    ie = _modes(r, "Ie")
    if not r.jammed or r.jam is None or not ie:
        failures.append(f"the stiffest, N_s={stiffest}, is not jammed")
    elif not (np.sign(r.jam["delta_T_star"]) == np.sign(ie[0].delta_T_star)
              and abs(r.jam["delta_T_star"]) > tol["P8_near"]):
        failures.append(f"N_s={stiffest} jams at delta_T* {r.jam['delta_T_star']:+.3f}, not "
                        f"around Ie ({ie[0].delta_T_star:+.3f})")
    others = [n for n in results if n != stiffest and results[n].jammed]
    if others:
        failures.append("jammed too: " + ", ".join(f"N_s={n}" for n in sorted(others)))
    stopped = [n for n in results if n != stiffest and _outcome(results[n])
               and not results[n].jammed]
    if stopped:  # a probe the solver stopped shows neither a jam nor its absence
        failures.append("the probe stopped: " + ", ".join(f"N_s={n}" for n in sorted(stopped)))
    return Verdict.of(failures)


def p9_stable_mode_ii(result: LandscapeResult, tol: Mapping[str, float]) -> Verdict:
    """P9, figure 9b: a symmetric landscape, a stable mode II (at ``delta_T* = 0``), both
    mode I stable."""
    failures = []
    if _outcome(result):
        return Verdict(False, _outcome(result))
    two = _central_ii(result)
    if two is None or not (two.stable and two.stable_from_slope):
        failures.append("mode II not stable")
    elif abs(two.delta_T_star) >= tol["P9_centre"]:
        failures.append(f"mode II at {two.delta_T_star:+.4f}, not at the centre")
    ones = sorted(_modes(result, "I"), key=lambda m: m.delta_T_star)
    outer = [ones[0], ones[-1]] if len(ones) >= 2 else []
    if len(outer) != 2 or not all(m.stable for m in outer):
        failures.append("the two mode I are not both stable")
    elif not (abs(outer[0].delta_T_star + outer[1].delta_T_star) < tol["P9_symmetry"]
              and abs(outer[0].U_star - outer[1].U_star) < tol["P9_symmetry"]):
        failures.append("the landscape is not symmetric (mode I at "
                        f"{outer[0].delta_T_star:+.3f} / {outer[1].delta_T_star:+.3f}, U* "
                        f"{outer[0].U_star:.3f} / {outer[1].U_star:.3f})")
    return Verdict.of(failures)


def _barrier(result: LandscapeResult) -> float | None:
    """Mode II's barrier (``U0``; -1 unstable), None where not judged (jammed, failed,
    no II)."""
    return None if _outcome(result) else result.mode_ii_barrier


def p10_thickness(results: Mapping[float, LandscapeResult]) -> Verdict:
    """P10, figure 10a (results by ``t*``: 0.02, 0.04, 0.06, 0.09): mode II grows more
    stable with the thickness up to 0.06 (its barrier rises), and at 0.09 it is unstable
    again."""
    ts = sorted(results)
    if len(ts) < 3:
        return Verdict(False, f"{len(ts)} thicknesses: the claim needs a rise and a loss")
    barriers = {t: _barrier(results[t]) for t in ts}
    failures = [f"t*={t:g}: {_outcome(results[t]) or 'no II'}" for t in ts
                if barriers[t] is None]
    if failures:
        return Verdict.of(failures)
    rising, last = ts[:-1], ts[-1]
    if not all(barriers[a] < barriers[b] for a, b in zip(rising, rising[1:], strict=False)):
        failures.append("the barrier does not rise with t* up to "
                        f"{rising[-1]:g}: " + ", ".join(f"{barriers[t]:+.3f}" for t in rising))
    if barriers[rising[-1]] <= 0:
        failures.append(f"II not stable at t*={rising[-1]:g}")
    if barriers[last] > 0:
        failures.append(f"II still stable at t*={last:g}")
    return Verdict.of(failures)


def p11_tuning(gap_series: Mapping[str, LandscapeResult],
               count_series: Mapping[str, LandscapeResult],
               tol: Mapping[str, float]) -> Verdict:
    """P11, figures 10b and 10c: the gap (at fixed t* and N_s) and the count (at fixed t*
    and d*) each tune mode II's stability: in each series at least two designs reach
    mode II and judge it, and their barriers differ by more than the tolerance (a stable
    and an unstable II differ by more than 1)."""
    failures = []
    for name, series in (("gap", gap_series), ("count", count_series)):
        judged = {k: b for k, r in series.items() if (b := _barrier(r)) is not None}
        if len(judged) < 2:
            failures.append(f"{name}: {len(judged)} of {len(series)} designs reach mode II")
        elif max(judged.values()) - min(judged.values()) <= tol["P11"]:
            failures.append(f"{name}: the barriers do not change ("
                            + ", ".join(f"{k} {b:+.3f}" for k, b in judged.items()) + ")")
    return Verdict.of(failures)

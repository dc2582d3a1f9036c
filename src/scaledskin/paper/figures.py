"""One function per figure of the paper: run its studies and return a :class:`Figure`,
the findings (P1-P11, docs/paper_findings.md) with the tool's own numbers, the results to
write and the landscape panels to draw. Nothing here writes a file; :mod:`scaledskin.face.reproduce`
does, under the output directory::

    {saved.folder}/         each result's files (scaledskin.save)
    {panel.name}.png        each panel's landscapes drawn together
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass

import numpy as np

from ..studies.compression import CompressionResult, compress
from ..studies.landscape import PROBE_SETTINGS, LandscapeResult, landscape
from .designs import bare_strip, normalised, paper_experiment
from .findings import Finding
from .tolerances import resolved
from .verdicts import (
    p6_bare_landscape,
    p7_one_face,
    p8_jams_around_ie,
    p9_stable_mode_ii,
    p10_thickness,
    p11_tuning,
)

__all__ = ["BARE_FIGURES", "DESIGNS", "FIGURES", "CompressionPanel", "Figure", "LandscapePanel",
           "Saved", "reporting"]

STEPS = 120  # probe steps per landscape (resolution 0.0045 in delta_T*)
JAM_STEPS = 60  # for the one-face studies, where several designs jam


@dataclass(frozen=True)
class Saved:
    """A study result to be written into its own folder.

    Attributes
    ----------
    folder : str
        Path relative to the output directory, e.g. ``"fig5/bare"``.
    result : CompressionResult or LandscapeResult
    profile_at : float or None
        Compression only: end shortening (length units) of the curvature profile files.
    """

    folder: str
    result: CompressionResult | LandscapeResult
    profile_at: float | None = None


@dataclass(frozen=True)
class LandscapePanel:
    """Landscapes drawn together as ``{name}.png`` (figures 5-7, 9, 10 of the paper).

    Attributes
    ----------
    name : str
        Figure name, also the folder of the landscapes' own files.
    title : str
    results : dict of str to LandscapeResult
        Label (legend entry) to result, in drawing order.
    """

    name: str
    title: str
    results: dict[str, LandscapeResult]

    def folder(self, label: str) -> str:
        """Folder of one landscape's files: ``"fig6/N_s3"`` for label ``"N_s=3"``."""
        return f"{self.name}/" + label.replace(" ", "_").replace("/", "_").replace("=", "")


@dataclass(frozen=True)
class CompressionPanel:
    """Compressions drawn together as ``{name}.png`` with their data in ``{name}.csv``: the
    force curves (figure 4c), or, with ``curvature_at``, the curvature profiles at that end
    shortening (figure 4d).

    Attributes
    ----------
    name, title : str
    results : dict of str to CompressionResult
        Label (legend entry) to result, in drawing order.
    curvature_at : float or None
        End shortening (length units) of the curvature profiles; None: force curves.
    """

    name: str
    title: str
    results: dict[str, CompressionResult]
    curvature_at: float | None = None


@dataclass(frozen=True)
class Figure:
    """What one figure of the paper computed.

    Attributes
    ----------
    findings : tuple of Finding
        The paper's statements beside the tool's numbers.
    saved : tuple of Saved
        Every result to write, the panels' landscapes included.
    panels : tuple of LandscapePanel
        The landscape figures to draw.
    compression_panels : tuple of CompressionPanel
        The compression figures to draw.
    """

    findings: tuple[Finding, ...]
    saved: tuple[Saved, ...] = ()
    panels: tuple[LandscapePanel, ...] = ()
    compression_panels: tuple[CompressionPanel, ...] = ()


def _figure(findings: list[Finding], saved: tuple[Saved, ...] = (),
            panels: tuple[LandscapePanel, ...] = (),
            compression_panels: tuple[CompressionPanel, ...] = ()) -> Figure:
    """A :class:`Figure` whose ``saved`` also lists every landscape of its panels."""
    from_panels = tuple(Saved(p.folder(label), r) for p in panels for label, r in p.results.items())
    return Figure(tuple(findings), saved + from_panels, panels, compression_panels)


def _landscapes(name: str, designs: dict, title: str, steps: int = STEPS) -> LandscapePanel:
    results = {label: _done(landscape(design, 0.1, steps=steps, settings=PROBE_SETTINGS))
               for label, design in designs.items()}
    return LandscapePanel(name, title, results)


#: the one-face landscapes (figures 6, 7) drawn as the paper draws them, mode Ie on the left
#: (delta_T* < 0) and the intrados on the right ("right side on the graph"): the scales on
#: the bottom face, the imperfection bowing the strip down, toward Ie. The mirror image of
#: scales on top bowed up: the same numbers, delta_T* of the opposite sign
PAPER_SIDE = {"face": "bottom", "curvature_star": -1e-4}

#: the designs (studies) each figure computes: one progress report each
DESIGNS = {"fig2b": 1, "fig4": 3, "fig5": 1, "fig6": 3, "fig7": 6, "fig9": 3, "fig10": 10}
_ON_DESIGN: ContextVar[Callable[[], None] | None] = ContextVar("scaledskin_on_design",
                                                               default=None)


@contextmanager
def reporting(on_design: Callable[[], None]) -> Iterator[None]:
    """Within the block, ``on_design()`` is called as each design of a figure is computed
    (:data:`DESIGNS` of them per figure): the figures stay pure functions, observed."""
    token = _ON_DESIGN.set(on_design)
    try:
        yield
    finally:
        _ON_DESIGN.reset(token)


def _done(result):
    """Report one computed design (:func:`reporting`) and pass its result on."""
    on_design = _ON_DESIGN.get()
    if on_design is not None:
        on_design()
    return result


def _mode(result: LandscapeResult, kind: str, near: float = 0.0):
    candidates = [m for m in result.modes if m.kind == kind]
    return min(candidates, key=lambda m: abs(m.delta_T_star - near)) if candidates else None


def _describe(result: LandscapeResult) -> str:
    return ", ".join(f"{m.kind} {m.delta_T_star:+.3f} {'stable' if m.stable else 'unstable'}"
                     for m in result.modes)


def _ii_stability(result: LandscapeResult) -> float | None:
    """Smallest energy barrier around a stable mode II near delta_T* = 0; -1 when II is
    unstable, None when absent or jammed (:attr:`LandscapeResult.mode_ii_barrier`)."""
    return result.mode_ii_barrier


def _ii_verdict(result: LandscapeResult) -> str:
    """``jammed``, ``no II``, ``unstable`` or ``stable (barrier B)``."""
    verdict = result.mode_ii_verdict
    return f"stable (barrier {result.mode_ii_barrier:.2f} U0)" if verdict == "stable" else verdict


def _probe_outcome(label: str, r: LandscapeResult) -> str:
    """Where a one-face design's probe ended, and its mode Ie's energy (its stiffness)."""
    ie = _mode(r, "Ie")
    state = (f"jammed at delta_T* {r.jam['delta_T_star']:+.3f}" if r.jammed and r.jam else
             f"II {r.mode_ii_verdict}" if r.reached_mirror else f"stopped ({r.status})")
    return f"{label}: {state}" + (f", U*(Ie) {ie.U_star:.3g}" if ie else "")


def _mm(value: float | None) -> str:
    return "none" if value is None else f"{value:.3g}"


def fig2b(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None) -> Figure:
    """Figure 2b: force against end shortening of the bare strip (P1)."""
    design = bare_strip()
    result = _done(compress(design, to=0.2 * design.membrane.length, steps=100))
    euler, f_cr = design.membrane.euler_load, result.critical_force
    tol = resolved(tolerances)
    ok = f_cr is not None and abs(f_cr / euler - 1) < tol["P1"]
    return _figure([Finding("P1", "bare strip critical force F_cr (N)",
                            f"4 pi^2 EI / L_m^2 = {euler:.3f}",
                            f"{f_cr:.4f} ({f_cr / euler - 1:+.2%})", ok,
                            "" if ok else "knee of the computed curve differs by more than 1 %")],
                   saved=(Saved("fig2b_bare_compression", result),))


def fig4(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None) -> Figure:
    """Figures 4c, 4d: the scaled strip in modes Ie and Ii (P2-P4)."""
    bare = _done(compress(bare_strip(), to=6.0, steps=120))
    runs = {mode: _done(compress(paper_experiment(curvature_star=sign * 1e-4, bond=bond,
                                                  limits=limits),
                                 to=6.0, steps=120))
            for mode, sign in (("Ie", 1.0), ("Ii", -1.0))}
    f_ie, f_bare = runs["Ie"].critical_force, bare.critical_force
    ratio = f_ie / f_bare if f_ie is not None and f_bare else float("nan")
    ii, ie = runs["Ii"], runs["Ie"]
    first, closed = ii.first_contact_delta_L, ii.all_closed_delta_L
    tol = resolved(tolerances)
    onsets = (first is not None and closed is not None and abs(first - 1.2) < tol["P3_first"]
              and abs(closed - 4.2) < tol["P3_closed"] and ie.n_scale_contacts.max() == 0)
    k_ii = ii.hinge_curvatures_at(6.0)["kappa_smeared"][1:-1]
    k_ie = ie.hinge_curvatures_at(6.0)["kappa_smeared"][1:-1]
    uniform = bool(np.all(k_ii > 0) and k_ii.max() / k_ii.min() < tol["P4"])
    localised = bool(np.sign(k_ie.min()) != np.sign(k_ie.max()))
    # a run that jammed before 6 mm has no state there to judge (its nearest is earlier)
    short = [f"{mode} jammed at {run.end_shortening[-1]:.3g} mm" for mode, run in runs.items()
             if run.end_shortening[-1] < 6.0 - 1e-9]
    rigid = "rigid bonded segments: only 3.5 mm of membrane bends (docs/validation.md)"
    return _figure([
        Finding("P2", "critical force, scaled / bare", "about 3", f"{ratio:.1f}",
                abs(ratio / 3 - 1) < tol["P2"], rigid),
        Finding("P3", "mode Ii first contact / all gaps closed (mm)", "1.2 / 4.2",
                f"{_mm(first)} / {_mm(closed)}; Ie: "
                f"{'no contact' if ie.n_scale_contacts.max() == 0 else 'contact'}",
                onsets, "the gaps close at a hinge rotation d/(t_m/2 + t); the rigid-link chain "
                "reaches it earlier (docs/validation.md)"),
        Finding("P4", "curvature at delta_L = 6 mm", "Ii near-uniform, Ie localised",
                "; ".join(short) if short else
                f"Ii gaps {np.round(k_ii, 3).tolist()}; Ie {np.round(k_ie, 3).tolist()} (1/mm)",
                uniform and localised and not short,
                "the compression locks before 6 mm (the membrane strain passes its limit)"
                if short else ""),
    ], saved=tuple(Saved(f"fig4_{mode}", run, profile_at=6.0) for mode, run in runs.items())
       + (Saved("fig4_bare", bare),),
       compression_panels=(
           CompressionPanel("fig4c", "scaled strip (six scales, one face) and bare strip",
                            {"mode Ie": ie, "mode Ii": ii, "bare membrane": bare}),
           CompressionPanel("fig4d", "modes Ie and Ii at 6 mm of end shortening",
                            {"mode Ie": ie, "mode Ii": ii}, curvature_at=6.0)))


def fig5(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None) -> Figure:
    """Figure 5: the bare strip's landscape (P5, P6)."""
    panel = _landscapes("fig5", {"bare": bare_strip()}, "bare membrane")
    result = panel.results["bare"]
    mode_i = [m for m in result.modes if m.kind == "I"]
    t_i = max(abs(m.delta_T_star) for m in mode_i) if mode_i else float("nan")
    bif = min((abs(b) for b in result.bifurcations), default=float("nan"))
    tol = resolved(tolerances)
    p6 = p6_bare_landscape(result, tol)
    return _figure([
        Finding("P5", "bare: mode I delta_T*; C-to-S bifurcation", "-0.19; -0.18",
                f"{-t_i:.3f}; {-bif:.3f}",
                abs(t_i - 0.19) < tol["P5"] and abs(bif - 0.18) < tol["P5"]),
        Finding("P6", "bare landscape", "two stable mirrored I, unstable II at 0",
                _describe(result), p6.agreed, p6.why),
    ], panels=(panel,))


def fig6(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None,
          unstated: dict | None = None) -> Figure:
    """Figure 6: one face, t/L_m = 0.05, L/L_m = 0.15, N_s = 3, 5, 6 (P7)."""
    unstate = unstated or {}
    designs = {f"N_s={n}": normalised(n, 0.05, length_star=0.15, **PAPER_SIDE, bond=bond,
                                      limits=limits, **unstate)
               for n in (3, 5, 6)}
    panel = _landscapes("fig6", designs, "one face, t*=0.05, L*=0.15", JAM_STEPS)
    results = panel.results
    parts = []
    for label, r in results.items():
        ie, ii, two = _mode(r, "Ie", -0.2), _mode(r, "Ii", 0.2), _mode(r, "II")
        touches = int(r.n_contacts.max())
        parts.append(f"{label}: contacts {touches}, " + (
            "jammed" if r.jammed else
            f"II {'stable' if two and two.stable else 'unstable'} at "
            f"{two.delta_T_star:+.4f}" if two else "no II")
            + (f", U*(Ie) {ie.U_star:.4f} vs U*(Ii) {ii.U_star:.4f}" if ie and ii else ""))
    verdict = p7_one_face({int(label.split("=")[1]): r for label, r in results.items()},
                          resolved(tolerances))
    return _figure([Finding("P7", "one face, N_s = 3, 5, 6", "3: no contact; 5, 6: intrados "
                            "energy rises, II shifts toward it, unstable, Ie lower and more "
                            "stable than Ii", "; ".join(parts), verdict.agreed,
                            verdict.why)], panels=(panel,))


def fig7(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None,
          unstated: dict | None = None) -> Figure:
    """Figure 7: one face, (a) d/L_m = 0.05, N_s = 3, t varied; (b) d/L_m = 0.01,
    t/L_m = 0.05, N_s varied (P8)."""
    unstate = unstated or {}
    a = _landscapes("fig7a", {f"t*={t}": normalised(3, t, gap_star=0.05, **PAPER_SIDE,
                                                   bond=bond, limits=limits, **unstate)
                              for t in (0.02, 0.05, 0.08)}, "one face, d*=0.05, N_s=3",
                    JAM_STEPS)
    b = _landscapes("fig7b", {f"N_s={n}": normalised(n, 0.05, gap_star=0.01, **PAPER_SIDE,
                                                   bond=bond, limits=limits, **unstate)
                              for n in (3, 6, 9)}, "one face, d*=0.01, t*=0.05", JAM_STEPS)
    shown = "; ".join(_probe_outcome(label, r) for label, r in b.results.items())
    verdict = p8_jams_around_ie({int(label.split("=")[1]): r for label, r in b.results.items()},
                                resolved(tolerances))
    return _figure([Finding("P8", "one face, d* = 0.01, many short scales", "the stiffest "
                            "design jams around Ie", shown, verdict.agreed, verdict.why)],
                   panels=(a, b))


def fig9(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None,
          unstated: dict | None = None) -> Figure:
    """Figure 9: t/L_m = 0.04, d/L_m = 0.05, N_s = 3 on (a) one face each, (b) both (P9)."""
    unstate = unstated or {}
    a = _landscapes("fig9a", {face: normalised(3, 0.04, gap_star=0.05, face=face, bond=bond,
                                               limits=limits, **unstate)
                              for face in ("top", "bottom")}, "one face each")
    b = _landscapes("fig9b", {"both": normalised(3, 0.04, gap_star=0.05, face="both",
                                                 bond=bond, limits=limits, **unstate)},
                    "both faces")
    r = b.results["both"]
    verdict = p9_stable_mode_ii(r, resolved(tolerances))
    return _figure([Finding("P9", "both faces, t* = 0.04, d* = 0.05, N_s = 3",
                            "symmetric, stable II, both I stable", _describe(r),
                            verdict.agreed, verdict.why)], panels=(a, b))


def fig10(bond: dict | None = None, tolerances: dict | None = None,
          limits: dict | None = None,
          unstated: dict | None = None) -> Figure:
    """Figure 10: both faces, (a) t varied, (b) d varied, (c) N_s varied (P10, P11)."""
    unstate = unstated or {}
    panels = (
        _landscapes("fig10a", {f"t*={t}": normalised(3, t, gap_star=0.05, face="both",
                                                     bond=bond, limits=limits,
                                                     **unstate)
                               for t in (0.02, 0.04, 0.06, 0.09)}, "both faces, d*=0.05"),
        _landscapes("fig10b", {f"d*={d}": normalised(3, 0.04, gap_star=d, face="both",
                                                     bond=bond, limits=limits, **unstate)
                               for d in (0.03, 0.05, 0.08)}, "both faces, t*=0.04"),
        _landscapes("fig10c", {f"N_s={n}": normalised(n, 0.04, gap_star=0.03, face="both",
                                                      bond=bond, limits=limits, **unstate)
                               for n in (2, 3, 4)}, "both faces, d*=0.03, t*=0.04"),
    )
    a, b, c = (panel.results for panel in panels)

    def show(results):
        return ", ".join(f"{k}: {_ii_verdict(r)}" for k, r in results.items())

    thickness = p10_thickness({float(k.split("=")[1]): r for k, r in a.items()})
    tuning = p11_tuning(b, c, resolved(tolerances))
    return _figure([
        Finding("P10", "both faces, t* rising: II barrier", "rises to t* = 0.06, lost at 0.09",
                show(a), thickness.agreed, thickness.why + (
                    "" if thickness.agreed else ": with rigid bonded segments the closing "
                    "gaps of thick two-faced scales lock the probe far earlier than in the "
                    "paper (see P2)")),
        Finding("P11", "both faces, gap and count tune II", "II stability tuned by d and N_s",
                f"d: {show(b)}; N_s: {show(c)}", tuning.agreed, tuning.why),
    ], panels=panels)


#: figure name to its computation, ``(bond=None, tolerances=None, limits=None) -> Figure``
#: (``bond``: a compliant bond's table for every scaled design, None: the paper's rigid
#: bond; ``tolerances``: overrides of :data:`.tolerances.TOLERANCES`; ``limits``: the
#: ``[limits]`` of every scaled design, :data:`.designs.NO_LIMITS` for the plain model)
FIGURES = {"fig2b": fig2b, "fig4": fig4, "fig5": fig5, "fig6": fig6, "fig7": fig7,
           "fig9": fig9, "fig10": fig10}
#: the figures whose designs have no scales: a bond changes nothing in them
BARE_FIGURES = ("fig2b", "fig5")

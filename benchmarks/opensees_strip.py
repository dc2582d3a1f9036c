"""The bare clamped strip in OpenSeesPy, for the benchmark in ``bench_bare_strip.py``.

Units: N, mm, MPa. The model is the same discrete model as scaledskin's bare strip:

- nodes on a circular arc of arc length L (ends on y = 0) and curvature ``kappa_star / L``
  (positive: bows toward +y), equally spaced in arc length;
- ``geomTransf Corotational`` + ``element elasticBeamColumn`` (E, A, I): OpenSees's 2D
  co-rotational transformation is Crisfield's (chord-based axial strain ``l - l0``, end
  rotations relative to the chord) and the basic elastic element has the local energy
  ``EA/(2 l0) u^2 + (2 EI/l0)(th1^2 + th1 th2 + th2^2)``, i.e. exactly the spec's element;
- left end fixed (x, y, theta); right end: y and theta fixed, x prescribed.

Two ways of prescribing the end shortening are offered:

- ``"sp"`` (default): a non-homogeneous single-point constraint on the right end's x,
  ramped by ``LoadControl`` in equal steps. The prescribed DOF is removed from the system,
  as in scaledskin (Newton on the free DOFs only). ``constraints`` must be
  ``Transformation`` (elimination); OpenSees's ``Plain`` handler silently replaces a
  non-homogeneous sp by a homogeneous one (the end would not move), so it is refused.
- ``"dispcontrol"``: the right end's x is a free DOF loaded by a reference force of -1 N,
  and ``integrator DisplacementControl`` on that DOF solves for the load factor. The load
  factor is then F_L. One more (bordered) unknown per iteration.

F_L (compression positive) is the x reaction at the left (fixed) end, sign-flipped so that
a compressed strip gives a positive value.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np


def opensees_available() -> tuple[bool, str]:
    """(True, version) if ``openseespy.opensees`` imports, else (False, reason)."""
    try:
        import openseespy.opensees as ops  # noqa: F401
    except Exception as exc:  # ImportError, or OSError for a missing libblas/liblapack
        return False, f"{type(exc).__name__}: {exc}"
    try:
        version = ops.version()
    except Exception:
        version = "unknown"
    return True, str(version)


@dataclass
class StripProblem:
    """The bare strip (defaults: the paper's experiment)."""

    length: float = 50.0  # mm
    thickness: float = 1.4  # mm
    width: float = 10.0  # mm
    modulus: float = 4.5  # MPa
    kappa_star: float = 1e-4  # kappa * L; + bows toward +y
    elements: int = 40
    end_shortening: float = 10.0  # mm (delta_L / L = 0.2)
    steps: int = 100

    @property
    def area(self) -> float:
        return self.width * self.thickness

    @property
    def inertia(self) -> float:
        return self.width * self.thickness**3 / 12.0

    @property
    def euler_load(self) -> float:
        """Clamped-clamped Euler load 4 pi^2 EI / L^2 (0.162 N for the defaults)."""
        return 4.0 * math.pi**2 * self.modulus * self.inertia / self.length**2


def arc_nodes(length: float, kappa_star: float, elements: int) -> np.ndarray:
    """Node coordinates (elements + 1, 2) on the reference arc.

    As in ``scaledskin.model.geometry.arc_points``: an arc of *arc length* ``length`` and
    curvature ``kappa_star / length``, centred on x = L/2, ends on y = 0, nodes equally
    spaced in arc length, bowing toward +y for ``kappa_star > 0``. Its chord is shorter
    than L by ``L kappa_star^2 / 24`` (2e-4 mm for kappa_star = 1e-2): the arc "through
    (0, 0) and (L, 0)" to that accuracy. ``kappa_star = 0`` gives the straight strip.
    """
    n = elements + 1
    s = np.linspace(0.0, length, n)
    if kappa_star == 0.0:
        return np.column_stack([s, np.zeros(n)])
    kappa = kappa_star / length
    if abs(kappa_star) > 2.0 * math.pi:
        raise ValueError("|kappa_star| > 2 pi: the arc would close on itself")
    psi = kappa * (s - 0.5 * length)  # tangent angle measured from the mid-point
    psi_end = 0.5 * kappa * length
    x = 0.5 * length + np.sin(psi) / kappa
    # cos(psi) - cos(psi_end) in product form: exact for tiny curvatures (kappa_star = 1e-4)
    y = 2.0 * np.sin(0.5 * (psi_end + psi)) * np.sin(0.5 * (psi_end - psi)) / kappa
    return np.column_stack([x, y])


@dataclass
class OpenSeesSettings:
    control: str = "sp"  # "sp" (LoadControl + sp constraint) or "dispcontrol"
    system: str = "BandGeneral"  # BandGeneral | BandSPD | ProfileSPD | UmfPack | FullGeneral
    constraints: str = "Transformation"  # Transformation | Plain
    numberer: str = "RCM"
    # NormUnbalance | NormDispIncr | EnergyIncr | NormDispAndUnbalance
    test: str = "NormUnbalance"
    # absolute: 2-norm of the unbalanced force vector (N and N mm) for NormUnbalance
    tolerance: float = 1e-8
    # 2-norm of the Newton increment (mm, rad): NormDispAndUnbalance only
    increment_tolerance: float = 1e-8
    max_iterations: int = 50
    algorithm: str = "Newton"


@dataclass
class StripResult:
    end_shortening: np.ndarray
    force: np.ndarray  # F_L, compression positive (N)
    mid_deflection: np.ndarray  # y displacement of the mid node (mm), from the reference arc
    mid_y0: float  # y of the mid node in the reference (imperfect) geometry
    iterations: np.ndarray  # Newton iterations per step
    status: str  # "converged" or "failed at step k"
    final_y: np.ndarray = field(default_factory=lambda: np.zeros(0))  # node y at the last step
    energy: np.ndarray | None = None  # strain energy (N mm), when recorded
    seconds: float = 0.0  # model construction + analysis
    settings: OpenSeesSettings = field(default_factory=OpenSeesSettings)


def _build(ops, problem: StripProblem, s: OpenSeesSettings):
    """The model, its end-shortening pattern (1) and the analysis options; no integrator.

    Returns (reference node coordinates, number of nodes, left, right and mid node tags).
    """
    if problem.elements % 2:
        raise ValueError("use an even number of elements so that a node sits at mid-span")
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    xy = arc_nodes(problem.length, problem.kappa_star, problem.elements)
    n = len(xy)
    for i, (x, y) in enumerate(xy, start=1):
        ops.node(i, float(x), float(y))
    left, right, mid = 1, n, problem.elements // 2 + 1
    if s.control not in ("sp", "dispcontrol"):
        raise ValueError(f"unknown control {s.control!r}")
    if s.control == "sp" and s.constraints == "Plain":
        # OpenSees's PlainHandler silently treats a non-homogeneous sp as homogeneous
        # (it warns "homogeneous constraint assumed"): the end would never move.
        raise ValueError("control='sp' needs constraints 'Transformation'")
    ops.fix(left, 1, 1, 1)
    ops.fix(right, 0, 1, 1)  # x: driven by the sp below, or free under DisplacementControl
    ops.geomTransf("Corotational", 1)
    modulus, area, inertia = problem.modulus, problem.area, problem.inertia
    for e in range(1, n):
        ops.element("elasticBeamColumn", e, e, e + 1, area, modulus, inertia, 1)

    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    if s.control == "sp":
        # Unit sp; LoadControl with dlambda = delta/steps scales it to -delta at the end.
        ops.sp(right, 1, -problem.end_shortening)
    else:
        ops.load(right, -1.0, 0.0, 0.0)

    ops.system(s.system)
    ops.constraints(s.constraints)
    ops.numberer(s.numberer)
    if s.test in ("NormDispAndUnbalance", "NormDispOrUnbalance"):
        ops.test(s.test, s.increment_tolerance, s.tolerance, s.max_iterations, 0)
    else:
        ops.test(s.test, s.tolerance, s.max_iterations, 0)
    ops.algorithm(s.algorithm)
    return xy, n, left, right, mid


def _strain_energy(ops, n: int) -> float:
    return sum(0.5 * float(np.dot(ops.basicForce(e), ops.basicDeformation(e)))
               for e in range(1, n))


def run_opensees(
    problem: StripProblem, settings: OpenSeesSettings | None = None, record_energy: bool = False
) -> StripResult:
    """Build the model and run the compression; wall time includes model construction.

    ``record_energy``: also record the strain energy (sum over elements of
    ``0.5 q . v`` from the basic forces and deformations, exact for the elastic element).
    Off for timed runs.
    """
    import openseespy.opensees as ops

    s = settings or OpenSeesSettings()
    t0 = time.perf_counter()
    xy, n, left, right, mid = _build(ops, problem, s)
    dd = problem.end_shortening / problem.steps
    if s.control == "sp":
        ops.integrator("LoadControl", 1.0 / problem.steps)
    else:
        ops.integrator("DisplacementControl", right, 1, -dd)
    ops.analysis("Static")

    k = problem.steps + 1
    delta = np.zeros(k)
    force = np.zeros(k)
    mid_v = np.zeros(k)
    iters = np.zeros(k, dtype=int)
    energy = np.zeros(k) if record_energy else None
    status = "converged"
    done = 1
    for step in range(1, k):
        ok = ops.analyze(1)
        if ok != 0:
            status = f"failed at step {step}"
            break
        iters[step] = ops.testIter()
        ops.reactions()
        delta[step] = -ops.nodeDisp(right, 1)
        force[step] = ops.nodeReaction(left, 1)
        mid_v[step] = ops.nodeDisp(mid, 2)
        if energy is not None:
            energy[step] = _strain_energy(ops, n)
        done = step + 1
    seconds = time.perf_counter() - t0
    final_y = xy[:, 1] + np.array([ops.nodeDisp(i, 2) for i in range(1, n + 1)])
    ops.wipe()
    return StripResult(
        end_shortening=delta[:done],
        force=force[:done],
        mid_deflection=mid_v[:done],
        mid_y0=float(xy[mid - 1, 1]),
        iterations=iters[:done],
        status=status,
        final_y=final_y,
        energy=None if energy is None else energy[:done],
        seconds=seconds,
        settings=s,
    )


@dataclass
class ProbeResult:
    """A displacement-controlled probe of the mid-node's y after the compression."""

    delta_T: np.ndarray  # mid-node y displacement from the reference arc (mm), sorted
    F_T: np.ndarray  # transverse force on the mid-node (N, +y): the load factor
    energy: np.ndarray | None  # strain energy (N mm) per state, when recorded
    start: float  # mid-node y displacement after the compression (mm)
    energy_start: float  # strain energy after the compression (N mm), when recorded
    iterations: np.ndarray  # Newton iterations per step, all steps
    steps: int  # analysis steps in all (compression, outward, back, across)
    status: str


def run_opensees_probe(
    problem: StripProblem,
    across_steps: int,
    outward_steps: int,
    reach: float = 1.4,
    settings: OpenSeesSettings | None = None,
    record_energy: bool = False,
) -> ProbeResult:
    """The landscape probe of the bare strip in OpenSees.

    Compress as :func:`run_opensees` (``sp`` + LoadControl, ``problem.steps`` steps to
    ``problem.end_shortening``), hold the end (``loadConst``), and drive the mid-node's y
    with ``integrator DisplacementControl`` (a unit transverse load on the mid-node whose
    load factor is ``F_T``): from its compressed value ``v0`` out to ``reach v0`` in
    ``outward_steps`` steps, then back and across to ``-reach v0`` with the same step,
    ``outward_steps + across_steps`` steps (the way back repeats the outward states and is
    not recorded). Targets and steps are those of scaledskin's landscape when
    ``outward_steps = max(4, int(n (reach - 1) / (2 reach)))`` and
    ``across_steps = int(n (1 + reach) / (2 reach))``. One compression instead of two.

    Plain Newton stays on the branch it is on (the symmetric one for the bare strip) and
    does not switch at a bifurcation.
    """
    import openseespy.opensees as ops

    s = settings or OpenSeesSettings()
    if s.control != "sp":
        raise ValueError("the probe compresses with control='sp'")
    xy, n, left, right, mid = _build(ops, problem, s)
    ops.integrator("LoadControl", 1.0 / problem.steps)
    ops.analysis("Static")
    iters: list[int] = []
    for step in range(1, problem.steps + 1):
        if ops.analyze(1) != 0:
            ops.wipe()
            return ProbeResult(np.zeros(0), np.zeros(0), None, math.nan, math.nan,
                               np.array(iters), step, f"compression failed at step {step}")
        iters.append(ops.testIter())
    v0 = ops.nodeDisp(mid, 2)
    u0 = _strain_energy(ops, n) if record_energy else math.nan
    ops.loadConst("-time", 0.0)  # the end shortening stays as it is
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ops.load(mid, 0.0, 1.0, 0.0)
    delta, force, energy = [v0], [0.0], [u0]
    status = "converged"
    step_size = (reach - 1.0) * v0 / outward_steps
    plan = [(outward_steps, step_size, True), (outward_steps, -step_size, False),
            (across_steps, -(1.0 + reach) * v0 / across_steps, True)]
    steps = problem.steps
    for count, size, record in plan:
        ops.integrator("DisplacementControl", mid, 2, size)
        ops.analysis("Static")
        for _ in range(count):
            steps += 1
            if ops.analyze(1) != 0:
                status = f"probe failed at step {steps} (delta_T = {delta[-1]:.4g} mm)"
                break
            iters.append(ops.testIter())
            if record:
                delta.append(ops.nodeDisp(mid, 2))
                force.append(ops.getLoadFactor(2))
                energy.append(_strain_energy(ops, n) if record_energy else math.nan)
        if status != "converged":
            break
    ops.wipe()
    order = np.argsort(delta, kind="stable")
    return ProbeResult(np.asarray(delta)[order], np.asarray(force)[order],
                       np.asarray(energy)[order] if record_energy else None, v0, u0,
                       np.array(iters), steps, status)


def half_waves(result: StripResult) -> int:
    """Number of interior extrema of the final deflected shape (1: mode I; 3, 5: higher)."""
    dy = np.diff(result.final_y)
    dy = dy[np.abs(dy) > 1e-9 * max(1.0, np.abs(result.final_y).max())]
    return int(np.sum(np.sign(dy[1:]) != np.sign(dy[:-1])))


def buckled(result: StripResult, problem: StripProblem, factor: float = 2.0) -> bool:
    """True if F_L stays below ``factor`` x the Euler load (the strip left the straight path)."""
    return bool(np.max(result.force) < factor * problem.euler_load)


if __name__ == "__main__":  # quick look: python benchmarks/opensees_strip.py
    ok, info = opensees_available()
    if not ok:
        raise SystemExit(f"openseespy not importable: {info}")
    p = StripProblem()
    for ks in (1e-4, 1e-3, 1e-2):
        p.kappa_star = ks
        r = run_opensees(p)
        print(
            f"kappa*={ks:g}: {r.status}, max F_L/F_E = {r.force.max() / p.euler_load:.3f}, "
            f"final F_L = {r.force[-1]:.4f} N, final mid v = {r.mid_deflection[-1]:+.3f} mm, "
            f"{r.seconds * 1e3:.1f} ms, iters {r.iterations.sum()}"
        )

r"""Exact reference solutions of the clamped extensible elastica (independent of the solver).

This module is a self-contained reference (numpy/scipy only, nothing from ``scaledskin``)
used to validate the discrete co-rotational beam model. It solves the continuum limit of
2-node Euler-Bernoulli co-rotational beams with element energy
``EA/(2 l0) u^2 + 2EI/l0 (th1^2 + th1 th2 + th2^2)`` to ODE tolerance (~1e-10).

Model
-----
Reference arc length ``s`` in ``[0, L]``; the beam is initially straight along x. With the
axial strain ``eps`` and the curvature ``dtheta/ds`` both measured per *reference* length,

.. math::

    x' = (1+\varepsilon)\cos\theta, \quad y' = (1+\varepsilon)\sin\theta, \quad
    \theta' = M/EI, \\
    M' = -(1+\varepsilon)\,(F_y\cos\theta - F_x\sin\theta), \quad
    \varepsilon = N/EA, \quad N = F_x\cos\theta + F_y\sin\theta,

where ``(F_x, F_y)`` is the force that the part ``s' > s`` exerts on the part ``s' < s``
and ``M`` the matching (counter-clockwise) moment. Without distributed load the force is
piecewise constant: ``F_x = -P`` (``P > 0`` compressive) and ``F_y = V`` (shear). A point
force ``F_T`` (along +y) at the mid-point ``s = L/2`` makes ``V`` jump:
``F_T = V_left - V_right``. These are the stationarity conditions of the stored energy

.. math::  U = \int_0^L \tfrac12 EA\,\varepsilon^2 + \tfrac12 EI\,\theta'^2 \, ds,

so that ``dU = P d(delta) + F_T d(delta_T)`` (checked by the tests).

Boundary conditions: ``x = y = theta = 0`` at ``s = 0``; ``x = L - delta``, ``y = 0``,
``theta = 0`` at ``s = L`` (both ends clamped, end shortening ``delta``).

Straight solution and thresholds: ``P = EA delta/L``, ``U = EA delta^2/(2L)``. Linearising
about it, ``EI theta'' = -(1 - P/EA) P theta``, so mode ``n`` (``lambda_1 L = 2 pi`` for the
symmetric mode I, ``lambda_2 L = 8.9868`` with ``tan(lambda L/2) = lambda L/2`` for the
antisymmetric mode II) bifurcates at ``P (1 - P/EA) = EI lambda_n^2``, i.e. slightly
*above* the Euler load ``EI lambda_n^2`` (by a relative ``P/EA``), at
``delta_cr = P_cr L / EA``.

Solution method: shooting. ``solve_ivp`` (DOP853, rtol 1e-11) integrates the state
``(x, y, theta, M, U)`` (the energy is an extra ODE state) in dimensionless form (lengths
/ L, forces / (EI/L^2), moments / (EI/L), energy / (EI/L)); ``scipy.optimize.root``
solves for the unknown end loads. Mode I is started from the inextensible
elliptic-integral solution, mode II by continuation from its linear buckling mode, and the
mid-point probe branches by continuation in ``delta_T``.

Units: any consistent set; e.g. mm, N, MPa give forces in N, energies in N mm (mJ).

Paper strip (E = 4.5 MPa, L = 50 mm, t = 1.4 mm, w = 10 mm: A = 14 mm^2, I = 2.28667 mm^4,
EI = 10.29 N mm^2, EI/L^2 = 4.116e-3 N, EA L^2/EI = 15306), values of this module
(``P* = P L^2/EI``; "inext." = :func:`inextensible_clamped_compression` at the same delta)::

    P_cr = 0.162914 N (Euler 4 pi^2 EI/L^2 = 0.162493 N), delta_cr = 0.129297 mm
    P_cr(mode II) = 0.334193 N, delta_cr(mode II) = 0.265232 mm

    delta/L  P [N]     P*        |y(L/2)|/L  U [N mm]  | inext. P*  |y|/L     U [N mm]
    0.05     0.166877  40.54353  0.136465    0.401409  | 40.49397   0.140111  0.411408
    0.10     0.171299  41.61774  0.192427    0.824074  | 41.57026   0.194924  0.833574
    0.20     0.180986  43.97128  0.264660    1.704286  | 43.92916   0.266319  1.712861

    The inextensible deflection is 2.7 %, 1.3 %, 0.6 % too large (the pre-buckling
    shortening P L/EA is not available for bending).

    Mid-point probe (U* = U / U_mode_I, F_T* = F_T L^2/EI, same delta):
    delta/L  mode II P*  mode II U*  bifurcation delta_T/L  F_T*     U*       P*
    0.05     82.5557     1.98654     -0.129366              28.4710  1.05362  81.5910
    0.10     84.0899     2.00808     -0.184863              42.9913  1.04231  82.0188
    0.20     87.1195     2.00480     -0.254811              66.7267  1.04186  82.7625

    (paper, delta/L = 0.1: mode I delta_T* = -0.19, bifurcation at delta_T* = -0.18.)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, root
from scipy.special import ellipe, ellipk

__all__ = [
    "ElasticaState",
    "critical_force",
    "critical_end_shortening",
    "inextensible_clamped_compression",
    "clamped_compression",
    "clamped_compression_curve",
    "mode_two",
    "midpoint_probe",
    "midpoint_probe_curve",
    "bifurcation_point",
]

_RTOL = 1e-11
_ATOL = 1e-13
_LAMBDA = {1: 2.0 * math.pi, 2: 8.986818916193436}  # lambda_n L, clamped-clamped
_N_SHAPE = 201
_STEP = 0.02  # continuation step in delta_T / L


@dataclass(frozen=True)
class ElasticaState:
    """One equilibrium of the clamped elastica (dimensional, user units).

    Attributes
    ----------
    end_shortening : float
        Imposed end shortening ``delta`` [length].
    force : float
        Horizontal end force ``P`` [force], compressive positive.
    mid_displacement : float
        Signed transverse displacement ``y(L/2)`` of the mid-point [length].
    mid_deflection : float
        ``|y(L/2)|`` [length].
    energy : float
        Stored strain energy ``U`` (axial + bending) [force x length].
    transverse_force : float
        Point force ``F_T = V_left - V_right`` applied along +y at ``s = L/2`` [force].
    shear_left, shear_right : float
        Shear ``V`` on ``[0, L/2)`` and ``(L/2, L]`` [force].
    clamp_moment : float
        Moment ``M(0) = EI theta'(0)`` at the fixed clamp [force x length].
    s, x, y, theta : numpy.ndarray
        Shape on ``N_SHAPE`` equally spaced reference arc lengths [length, rad].
    """

    end_shortening: float
    force: float
    mid_displacement: float
    mid_deflection: float
    energy: float
    transverse_force: float
    shear_left: float
    shear_right: float
    clamp_moment: float
    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray


@dataclass(frozen=True)
class _Beam:
    ei: float  # bending stiffness EI
    length: float
    alpha: float  # EA L^2 / EI (= 12 (L/t)^2 for a rectangular section)


def _beam(modulus: float, area: float, second_moment: float, length: float) -> _Beam:
    for name, val in (("modulus", modulus), ("area", area),
                      ("second_moment", second_moment), ("length", length)):
        if not (math.isfinite(val) and val > 0.0):
            raise ValueError(f"{name} must be positive and finite, got {val!r}")
    return _Beam(modulus * second_moment, length, area * length**2 / second_moment)


# --------------------------------------------------------------------------- ODE core


def _rhs(s, z, p, v, alpha):
    """Dimensionless elastica: z = (x, y, theta, m, u), forces (-p, v)."""
    c, sn = math.cos(z[2]), math.sin(z[2])
    eps = (v * sn - p * c) / alpha
    st = 1.0 + eps
    m = z[3]
    return [st * c, st * sn, m, -st * (v * c + p * sn), 0.5 * (alpha * eps * eps + m * m)]


def _integrate(z0, s0, s1, p, v, alpha, dense=False):
    with np.errstate(under="ignore"):  # benign (nextafter(0) in solve_ivp's step control)
        sol = solve_ivp(_rhs, (s0, s1), z0, method="DOP853", rtol=_RTOL, atol=_ATOL,
                        args=(p, v, alpha), dense_output=dense)
    if sol.status != 0:
        raise RuntimeError(f"elastica integration failed: {sol.message}")
    return sol


def _half(p, v, m0, alpha, dense=False):
    """Integrate the left half [0, 1/2] from the clamp."""
    return _integrate([0.0, 0.0, 0.0, m0, 0.0], 0.0, 0.5, p, v, alpha, dense)


def _full(p, vl, vr, m0, alpha, dense=False):
    """Integrate [0, 1/2] with shear vl, then [1/2, 1] with shear vr."""
    left = _half(p, vl, m0, alpha, dense)
    right = _integrate(left.y[:, -1], 0.5, 1.0, p, vr, alpha, dense)
    return left, right


def _solve(residual, guess, what):
    sol = root(residual, np.asarray(guess, float), method="hybr",
               options={"xtol": 1e-12, "eps": 1e-8})
    res = np.max(np.abs(residual(sol.x)))
    if res > 1e-8:
        raise RuntimeError(f"{what}: shooting did not converge (|residual| = {res:.2e})")
    return sol.x


def _make_state(beam: _Beam, dbar, p, vl, vr, m0) -> ElasticaState:
    """Integrate the converged solution densely and return it in user units."""
    left, right = _full(p, vl, vr, m0, beam.alpha, dense=True)
    sb = np.linspace(0.0, 1.0, _N_SHAPE)
    z = np.where(sb <= 0.5, left.sol(np.minimum(sb, 0.5)), right.sol(np.maximum(sb, 0.5)))
    f, ll = beam.ei / beam.length**2, beam.length
    ymid = float(left.y[1, -1]) * ll
    return ElasticaState(
        end_shortening=dbar * ll, force=p * f, mid_displacement=ymid,
        mid_deflection=abs(ymid), energy=float(right.y[4, -1]) * f * ll,
        transverse_force=(vl - vr) * f, shear_left=vl * f, shear_right=vr * f,
        clamp_moment=m0 * f * ll, s=sb * ll, x=z[0] * ll, y=z[1] * ll, theta=z[2].copy())


# --------------------------------------------------------------------------- thresholds


def _p_critical(alpha: float, mode: int) -> float:
    """Dimensionless bifurcation load: root of p (1 - p/alpha) = lambda_n^2 (small root)."""
    lam2 = _LAMBDA[mode] ** 2
    disc = 1.0 - 4.0 * lam2 / alpha
    if disc < 0.0:
        raise ValueError("beam too short/thick: no bifurcation from the straight state")
    return 2.0 * lam2 / (1.0 + math.sqrt(disc))


def critical_force(modulus: float, area: float, second_moment: float, length: float,
                   mode: int = 1) -> float:
    """Compressive force at which the straight clamped beam bifurcates.

    Parameters
    ----------
    modulus : float
        Young's modulus ``E`` [force / length^2], e.g. MPa.
    area, second_moment : float
        Cross-section area ``A`` [length^2] and second moment ``I`` [length^4].
    length : float
        Length ``L`` [length].
    mode : {1, 2}
        1: symmetric mode I (Euler load ``4 pi^2 EI / L^2``); 2: antisymmetric mode II
        (``8.18 pi^2 EI / L^2``).

    Returns
    -------
    float
        ``P_cr`` [force], the small root of ``P (1 - P/EA) = EI lambda_n^2`` (extensible:
        slightly above the Euler load).
    """
    beam = _beam(modulus, area, second_moment, length)
    return _p_critical(beam.alpha, mode) * beam.ei / length**2


def critical_end_shortening(modulus: float, area: float, second_moment: float,
                            length: float, mode: int = 1) -> float:
    """End shortening ``delta_cr = P_cr L / (E A)`` [length] at the bifurcation."""
    p_cr = critical_force(modulus, area, second_moment, length, mode)
    return p_cr * length / (modulus * area)


# --------------------------------------------------------------------------- mode I


def _elliptic_mode_one(dbar_bend: float) -> tuple[float, float, float, float]:
    """Inextensible clamped mode I (L = EI = 1): returns (p, m0, y_mid, u) for delta/L.

    Pendulum analogy: theta'' + lambda^2 sin(theta) = 0, k = sin(theta_max/2), four
    quarter waves: lambda = 4 K(k), delta/L = 2 (1 - E/K), y(1/2) = k/K,
    theta'(0) = 2 lambda k, U = 8 lambda (E - (1 - k^2) K).
    """
    if not 0.0 < dbar_bend < 2.0:
        raise ValueError("inextensible end shortening must lie in (0, 2 L)")
    with np.errstate(under="ignore"):
        m = brentq(lambda mm: 2.0 * (1.0 - ellipe(mm) / ellipk(mm)) - dbar_bend,
                   1e-300, 1.0 - 1e-16, xtol=1e-300, rtol=1e-15)
    kk, ee, k = ellipk(m), ellipe(m), math.sqrt(m)
    lam = 4.0 * kk
    return lam**2, 2.0 * lam * k, k / kk, 8.0 * lam * (ee - (1.0 - m) * kk)


def inextensible_clamped_compression(bending_stiffness: float, length: float,
                                     end_shortening: float) -> tuple[float, float, float]:
    """Classical inextensible clamped-clamped elastica, mode I (elliptic integrals).

    Parameters
    ----------
    bending_stiffness : float
        ``EI`` [force x length^2].
    length : float
        ``L`` [length].
    end_shortening : float
        ``delta`` in ``(0, 2L)`` [length].

    Returns
    -------
    force, mid_deflection, energy : float
        ``P = 16 K(k)^2 EI / L^2`` [force], ``|y(L/2)| = k L / K(k)`` [length],
        ``U = 32 K (E - (1-k^2) K) EI / L`` [force x length], with ``k`` from
        ``delta / L = 2 (1 - E(k)/K(k))`` (``K``, ``E``: complete elliptic integrals of
        modulus ``k``).
    """
    p, _, ymid, u = _elliptic_mode_one(end_shortening / length)
    return p * bending_stiffness / length**2, ymid * length, u * bending_stiffness / length


@functools.lru_cache(maxsize=256)
def _mode_one(alpha: float, dbar: float) -> tuple[float, float]:
    """Dimensionless mode I (p, m0), V = 0; shoot the half beam to theta = 0, x = (1-d)/2."""
    dcr = _p_critical(alpha, 1) / alpha
    p0, m00, _, _ = _elliptic_mode_one(max(dbar - dcr, 1e-12))

    def residual(u):
        z = _half(u[0], 0.0, u[1], alpha).y[:, -1]
        return [z[2], z[0] - 0.5 * (1.0 - dbar)]

    p, m0 = _solve(residual, [p0 * (1.0 + dcr), m00], "mode I")
    if m0 <= 0.0:
        raise RuntimeError("mode I shooting converged to the straight branch")
    return float(p), float(m0)


def clamped_compression(modulus: float, area: float, second_moment: float, length: float,
                        end_shortening: float) -> ElasticaState:
    """Mode I (symmetric C shape, bowing toward +y) of the clamped extensible elastica.

    Parameters
    ----------
    modulus : float
        Young's modulus ``E`` [force / length^2] (e.g. MPa with mm and N).
    area : float
        Cross-section area ``A`` [length^2].
    second_moment : float
        Second moment of area ``I`` [length^4].
    length : float
        Beam length ``L`` [length].
    end_shortening : float
        Imposed end shortening ``delta >= 0`` [length].

    Returns
    -------
    ElasticaState
        Below ``critical_end_shortening`` the straight state ``P = EA delta / L``,
        ``U = EA delta^2 / (2L)``; above it the buckled mode I (``V = 0``, inflection
        points near ``L/4`` and ``3L/4``).
    """
    beam = _beam(modulus, area, second_moment, length)
    dbar = end_shortening / length
    if dbar < 0.0:
        raise ValueError("end_shortening must be >= 0")
    if dbar <= _p_critical(beam.alpha, 1) / beam.alpha * (1.0 + 1e-9):
        return _make_state(beam, dbar, beam.alpha * dbar, 0.0, 0.0, 0.0)
    p, m0 = _mode_one(beam.alpha, dbar)
    return _make_state(beam, dbar, p, 0.0, 0.0, m0)


def clamped_compression_curve(modulus: float, area: float, second_moment: float,
                              length: float, end_shortenings) -> dict[str, np.ndarray]:
    """Mode I response over several end shortenings.

    Parameters
    ----------
    modulus, area, second_moment, length : float
        As in :func:`clamped_compression` (consistent units).
    end_shortenings : array_like
        End shortenings ``delta`` [length].

    Returns
    -------
    dict of numpy.ndarray
        ``end_shortening`` [length], ``force`` [force], ``mid_deflection`` [length],
        ``energy`` [force x length], one entry per requested ``delta``.
    """
    states = [clamped_compression(modulus, area, second_moment, length, float(d))
              for d in np.atleast_1d(np.asarray(end_shortenings, float))]
    keys = ("end_shortening", "force", "mid_deflection", "energy")
    return {k: np.array([getattr(st, k) for st in states]) for k in keys}


# --------------------------------------------------------------------------- mode II


def _mode_two_linear(dbar_bend: float) -> np.ndarray:
    """Linear mode II guess (p, v, m0), L = EI = 1: each half is a clamped-pinned column.

    y = a (lambda l (1 - cos lambda s) - lambda s + sin lambda s) on [0, l], l = 1/2,
    tan(lambda l) = lambda l; V = lambda^3 a, M(0) = lambda^3 l a; delta = a^2 int y1'^2.
    """
    lam, ell = _LAMBDA[2], 0.5
    s = np.linspace(0.0, ell, 2001)
    dy = -lam + lam**2 * ell * np.sin(lam * s) + lam * np.cos(lam * s)
    i1 = float(np.sum(0.5 * (dy[1:] ** 2 + dy[:-1] ** 2) * np.diff(s)))
    a = math.sqrt(dbar_bend / i1)
    return np.array([lam**2, lam**3 * a, lam**3 * ell * a])


@functools.lru_cache(maxsize=64)
def _mode_two(alpha: float, dbar: float) -> tuple[float, float, float]:
    """Dimensionless mode II (p, v, m0) by continuation in sqrt(delta - delta_cr2).

    Half beam: clamped at s = 0; at s = 1/2: y = 0, M = 0 (inflection), x = (1 - d)/2.
    """
    dcr = _p_critical(alpha, 2) / alpha
    if dbar <= dcr:
        raise ValueError("end shortening below the mode II bifurcation: no mode II")
    amp = math.sqrt(dbar - dcr)
    n = max(2, math.ceil(amp / 0.04))
    amps = amp * np.arange(1, n + 1) / n
    hist: list[np.ndarray] = []
    for a in amps:
        d = dcr + a * a

        def residual(u, d=d):
            z = _half(u[0], u[1], u[2], alpha).y[:, -1]
            return [z[3], z[1], z[0] - 0.5 * (1.0 - d)]

        if len(hist) < 2:
            guess = _mode_two_linear(a * a) * [1.0 + dcr, 1.0, 1.0]
        else:
            guess = 2.0 * hist[-1] - hist[-2]
        hist.append(_solve(residual, guess, "mode II"))
    p, v, m0 = hist[-1]
    return float(p), float(v), float(m0)


def mode_two(modulus: float, area: float, second_moment: float, length: float,
             end_shortening: float) -> ElasticaState:
    """Mode II (antisymmetric S shape, ``delta_T = 0``, ``F_T = 0``) of the clamped elastica.

    Parameters
    ----------
    modulus, area, second_moment, length : float
        ``E`` [force/length^2], ``A`` [length^2], ``I`` [length^4], ``L`` [length].
    end_shortening : float
        ``delta`` [length], above ``critical_end_shortening(..., mode=2)``.

    Returns
    -------
    ElasticaState
        The S shape (left half bowing toward +y); point-symmetric about the mid-point,
        which is an inflection point on the axis; ``shear_left == shear_right`` (!= 0).
    """
    beam = _beam(modulus, area, second_moment, length)
    p, v, m0 = _mode_two(beam.alpha, end_shortening / length)
    return _make_state(beam, end_shortening / length, p, v, v, m0)


# --------------------------------------------------------------------------- probe


def _symmetric_solver(alpha, dbar):
    """Half-beam solver of the symmetric (C) probe branch: unknowns (p, v, m0), F_T = 2v."""

    def solve_at(ybar, guess):
        def residual(u):
            z = _half(u[0], u[1], u[2], alpha).y[:, -1]
            return [z[2], z[0] - 0.5 * (1.0 - dbar), z[1] - ybar]

        return _solve(residual, guess, "symmetric probe branch")

    return solve_at


def _antisymmetric_solver(alpha, dbar, theta_sign):
    """Full-beam solver of the S probe branch: unknowns (p, v_left, v_right, m0)."""

    def solve_at(ybar, guess):
        def residual(u):
            left, right = _full(u[0], u[1], u[2], u[3], alpha)
            z = right.y[:, -1]
            return [left.y[1, -1] - ybar, z[0] - (1.0 - dbar), z[1], z[2]]

        try:
            u = _solve(residual, guess, "S probe branch")
        except RuntimeError as exc:
            raise ValueError(f"{exc}: no S shape here (beyond the bifurcation point?)") from exc
        theta_mid = _half(u[0], u[1], u[3], alpha).y[2, -1]
        if theta_mid * theta_sign < 1e-6:
            raise ValueError("S branch collapsed onto the symmetric branch: "
                             "mid_displacement beyond the bifurcation point")
        return u

    return solve_at


def _continue(solve_at, t0, u0, targets, step=_STEP):
    """Natural-parameter continuation from (t0, u0) through the targets, in order."""
    ts, us, out = [t0], [np.asarray(u0, float)], []
    for target in targets:
        n = max(1, math.ceil(abs(target - ts[-1]) / step - 1e-9))
        for t in np.linspace(ts[-1], target, n + 1)[1:]:
            guess = us[-1]
            if len(us) > 1 and ts[-1] != ts[-2]:
                guess = us[-1] + (us[-1] - us[-2]) * (t - ts[-1]) / (ts[-1] - ts[-2])
            us.append(solve_at(t, guess))
            ts.append(t)
        out.append(us[-1])
    return out


def _branch_start(alpha, dbar, branch, sign):
    """(solve_at, t0, u0, to_full) of a probe branch; to_full(u) = (p, v_left, v_right, m0)."""
    if branch == "symmetric":
        p, m0 = _mode_one(alpha, dbar)
        y_one = float(_half(p, 0.0, m0, alpha).y[1, -1])
        return (_symmetric_solver(alpha, dbar), sign * y_one, np.array([p, 0.0, sign * m0]),
                lambda u: (u[0], u[1], -u[1], u[2]))
    if branch == "antisymmetric":
        p, v, m0 = _mode_two(alpha, dbar)
        theta_mid = float(_half(p, v, m0, alpha).y[2, -1])
        return (_antisymmetric_solver(alpha, dbar, math.copysign(1.0, theta_mid)), 0.0,
                np.array([p, v, v, m0]), lambda u: tuple(u))
    raise ValueError(f"branch must be 'symmetric' or 'antisymmetric', got {branch!r}")


def _probe(alpha, dbar, ybars, branch):
    """Full-beam parameters (p, v_left, v_right, m0) along a branch at each y(1/2)/L."""
    ybars = np.atleast_1d(np.asarray(ybars, float))
    out: list = [None] * ybars.size
    signs = (-1.0, 1.0) if branch == "symmetric" else (1.0,)
    for sign in signs:
        solve_at, t0, u0, to_full = _branch_start(alpha, dbar, branch, sign)
        mine = [i for i in range(ybars.size) if len(signs) == 1 or (ybars[i] >= 0) == (sign > 0)]
        for side in (1.0, -1.0):
            idx = sorted((i for i in mine if (ybars[i] - t0) * side >= 0 and out[i] is None),
                         key=lambda i: abs(ybars[i] - t0))
            for i, u in zip(idx, _continue(solve_at, t0, u0, [ybars[i] for i in idx]),
                            strict=True):
                out[i] = to_full(u)
    return out


def midpoint_probe_curve(modulus: float, area: float, second_moment: float, length: float,
                         end_shortening: float, mid_displacements,
                         branch: str = "symmetric") -> list[ElasticaState]:
    """Equilibria with the mid-point displacement ``y(L/2)`` prescribed (the landscape probe).

    Parameters
    ----------
    modulus, area, second_moment, length : float
        ``E`` [force/length^2], ``A`` [length^2], ``I`` [length^4], ``L`` [length].
    end_shortening : float
        Fixed end shortening ``delta`` [length] (above the mode I, resp. mode II,
        threshold).
    mid_displacements : array_like
        Prescribed ``delta_T = y(L/2)`` [length]; the mid-point's x is free.
    branch : {"symmetric", "antisymmetric"}
        ``"symmetric"``: C shapes symmetric about ``s = L/2``, continued from the mode I
        state bowing toward the sign of ``delta_T`` (there ``F_T = 0``).
        ``"antisymmetric"``: the S family, continued from mode II (``delta_T = 0``,
        ``F_T = 0``; left half toward +y); it has no mirror symmetry for
        ``delta_T != 0`` and ends on the symmetric branch at the bifurcation point
        (``|delta_T| <= |delta_T,b|``); ``ValueError`` beyond it.

    Returns
    -------
    list of ElasticaState
        One per requested ``delta_T``; ``transverse_force`` is the mid-point force
        ``F_T`` (along +y) [force] with ``dU/d(delta_T) = F_T``.
    """
    beam = _beam(modulus, area, second_moment, length)
    dbar = end_shortening / length
    params = _probe(beam.alpha, dbar, np.asarray(mid_displacements, float) / length, branch)
    return [_make_state(beam, dbar, *u) for u in params]


def midpoint_probe(modulus: float, area: float, second_moment: float, length: float,
                   end_shortening: float, mid_displacement: float,
                   branch: str = "symmetric") -> ElasticaState:
    """One probe equilibrium; see :func:`midpoint_probe_curve` for the parameters."""
    return midpoint_probe_curve(modulus, area, second_moment, length, end_shortening,
                                [mid_displacement], branch)[0]


# --------------------------------------------------------------------------- bifurcation


def _antisymmetric_det(alpha, u, rel=1e-6):
    """det d(y, M)(1/2) / d(v, m0) at fixed p: zero where the symmetric state admits an
    antisymmetric (S-type) perturbation with dp = 0, dV_left = dV_right, dy(1/2) = 0."""
    cols = []
    for j in (1, 2):
        h = rel * (1.0 + abs(u[j]))
        up, um = np.array(u, float), np.array(u, float)
        up[j] += h
        um[j] -= h
        zp, zm = _half(*up, alpha).y[:, -1], _half(*um, alpha).y[:, -1]
        cols.append([(zp[1] - zm[1]) / (2 * h), (zp[3] - zm[3]) / (2 * h)])
    return cols[0][0] * cols[1][1] - cols[0][1] * cols[1][0]


def _bifurcation(alpha, dbar, sign, step=0.005):
    """(y_b, u_b) on the symmetric branch where the S branch bifurcates (bracket + brentq)."""
    solve_at, t0, u0, _ = _branch_start(alpha, dbar, "symmetric", sign)
    ts, us = [t0], [u0]
    gs = [_antisymmetric_det(alpha, u0)]
    while gs[-1] * gs[0] > 0.0:
        if abs(ts[-1]) < step:
            raise RuntimeError("no C-to-S bifurcation found on the symmetric branch")
        ts.append(ts[-1] - sign * step)
        us.append(_continue(solve_at, ts[-2], us[-1], [ts[-1]])[0])
        gs.append(_antisymmetric_det(alpha, us[-1]))
    (ta, tb), (ua, ub) = ts[-2:], us[-2:]

    def at(t):
        return solve_at(t, ua + (ub - ua) * (t - ta) / (tb - ta))

    tb_ = brentq(lambda t: _antisymmetric_det(alpha, at(t)), ta, tb, xtol=1e-12, rtol=1e-12)
    return tb_, at(tb_)


def bifurcation_point(modulus: float, area: float, second_moment: float, length: float,
                      end_shortening: float, sign: int = -1) -> ElasticaState:
    """C-to-S bifurcation of the mid-point probe at fixed end shortening.

    Parameters
    ----------
    modulus, area, second_moment, length : float
        ``E`` [force/length^2], ``A`` [length^2], ``I`` [length^4], ``L`` [length].
    end_shortening : float
        Fixed ``delta`` [length].
    sign : {-1, 1}
        Side of the C: -1 follows the paper's figure 5 (mode I at ``delta_T < 0``).

    Returns
    -------
    ElasticaState
        The symmetric-branch state at the ``delta_T`` (``mid_displacement``) where its
        antisymmetric stiffness vanishes (found by bracketing a sign change of the 2x2
        antisymmetric shooting determinant, then ``brentq``); there the S branch of
        :func:`midpoint_probe_curve` meets it with equal ``P``, ``F_T`` and ``U``.
    """
    if sign not in (-1, 1):
        raise ValueError("sign must be -1 or 1")
    beam = _beam(modulus, area, second_moment, length)
    dbar = end_shortening / length
    _, u = _bifurcation(beam.alpha, dbar, float(sign))
    return _make_state(beam, dbar, u[0], u[1], -u[1], u[2])

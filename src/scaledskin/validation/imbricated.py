"""Closed-form kinematics of an endless chain of imbricated plates on hinges under uniform
bending (independent of the solver).

This module is a self-contained reference (the standard library and scipy only, nothing
from ``scaledskin``): the laws derived in ``docs/imbricated.md`` for the model of the
scale-covered-beam literature (Ghosh, Ebrahimi and Vaziri): thin rigid plates, pinned
``p`` apart on the surface of a membrane bent uniformly, each turning against it on a
rotational spring ``K``, every scale turning alike (periodic engagement). Equation numbers
are those of ``docs/imbricated.md``; curvatures are the membrane centre line's (1 /
length), angles rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

__all__ = ["ImbricatedChain"]


@dataclass(frozen=True)
class ImbricatedChain:
    """The chain: ``pitch`` ``p``, ``plate`` length ``l`` (pivot to tip), plate
    ``thickness`` ``t``, membrane thickness ``t_m`` (length units), the membrane's bending
    stiffness ``ei`` (force length^2) and the hinges' ``hinge`` ``K`` (force length / rad)."""

    pitch: float
    plate: float
    thickness: float
    membrane_thickness: float
    ei: float
    hinge: float

    def _turn(self, kappa: float) -> tuple[float, float]:
        """``(psi, R)``: the turn between two pivots and the pivots' circle's radius."""
        return kappa * self.pitch, 1.0 / kappa - 0.5 * self.membrane_thickness

    def gap(self, theta: float, kappa: float) -> float:
        """How far the tip of one plate stands off the next, along its normal (eq. 1)."""
        psi, radius = self._turn(kappa)
        return (radius * (math.sin(psi) * math.sin(theta) + (1.0 - math.cos(psi))
                          * math.cos(theta)) - self.plate * math.sin(psi) - self.thickness)

    def engagement(self, theta0: float) -> float:
        """The curvature at which the tips touch (eq. 2a)."""
        return brentq(lambda k: self.gap(theta0, k), 1e-9 / self.plate,
                      1.0 / (self.plate + self.membrane_thickness))

    def lock(self) -> float:
        """The kinematic lock (eq. 3): the largest gap over ``theta`` vanishes."""
        def largest(kappa):
            psi, radius = self._turn(kappa)
            return (2.0 * math.sin(0.5 * psi) * (radius - self.plate * math.cos(0.5 * psi))
                    - self.thickness)
        return brentq(largest, 1e-9 / self.plate,
                      1.0 / (0.5 * self.plate + self.membrane_thickness))

    def inclination(self, theta0: float, kappa: float) -> float:
        """``theta(kappa)`` after engagement (eq. 2b): the tip on the next plate."""
        return brentq(lambda x: self.gap(x, kappa), theta0,
                      0.5 * math.pi - 0.5 * kappa * self.pitch)

    def moment(self, theta0: float, kappa: float, mu: float = 0.0, h: float = 1e-7) -> float:
        """The energy law of the moment (eq. 4), with friction's work for ``mu > 0`` (eq.
        9), force length; between engagement and the (friction) lock."""
        theta = self.inclination(theta0, kappa)
        slope = (self.inclination(theta0, kappa + h) - theta) / h
        m = self.ei * kappa + self.hinge / self.pitch * (theta - theta0) * slope
        if mu:
            g_theta, s_theta = self.arms(theta, kappa)
            normal = self.hinge * (theta - theta0) / (g_theta - mu * s_theta)
            m += mu / self.pitch * normal * (self._slide(theta0, kappa + h)
                                             - self._slide(theta0, kappa)) / h
        return m

    def arms(self, theta: float, kappa: float) -> tuple[float, float]:
        """``(dg/dtheta, ds/dtheta)``: how a common lift of the scales opens the gap and
        slides the contact point along the next plate (eqs. 5, 6)."""
        psi, radius = self._turn(kappa)
        return (radius * (math.sin(psi) * math.cos(theta)
                          - (1 - math.cos(psi)) * math.sin(theta)),
                radius * (math.sin(psi) * math.sin(theta)
                          + (1 - math.cos(psi)) * math.cos(theta)))

    def _slide(self, theta0: float, kappa: float) -> float:
        """``s``, the contact point on the next plate from its pivot (eq. 5)."""
        return (self.plate * math.cos(kappa * self.pitch)
                - self.arms(self.inclination(theta0, kappa), kappa)[0])

    def critical_friction(self, theta0: float) -> float:
        """``mu_c``: at or above it the chain locks as the plates touch (eq. 8)."""
        g_theta, s_theta = self.arms(theta0, self.engagement(theta0))
        return g_theta / s_theta

    def friction_lock(self, theta0: float, mu: float) -> float:
        """Where the tips' normal force runs away, ``dg/dtheta = mu ds/dtheta`` (eq. 7);
        the engagement at or above ``mu_c``, the kinematic lock for ``mu = 0``."""
        k_e = self.engagement(theta0)
        if mu >= self.critical_friction(theta0):
            return k_e
        if mu == 0.0:
            return self.lock()

        def margin(kappa):
            g_theta, s_theta = self.arms(self.inclination(theta0, kappa), kappa)
            return g_theta - mu * s_theta
        return brentq(margin, k_e * (1 + 1e-9), self.lock() * (1 - 1e-9))

    def stiffened(self, theta0: float, mu: float = 0.0, ratio: float = 10.0,
                  h: float = 1e-8) -> float:
        """Where the law's tangent stiffness ``dM/dkappa`` reaches ``ratio`` times ``E I``
        (the criterion of the model's locking curvature, applied to the law); below
        ``mu_c``."""
        def excess(kappa):
            slope = (self.moment(theta0, kappa + h, mu)
                     - self.moment(theta0, kappa - h, mu)) / (2 * h)
            return slope - ratio * self.ei
        k_e, k_f = self.engagement(theta0), self.friction_lock(theta0, mu)
        return brentq(excess, k_e + 0.01 * (k_f - k_e), k_f * (1 - 1e-5))

"""Prototype of issue 20's bending study (item 5), for the session that builds it: pure
bending of the paper experiment by opposite clamp rotations (mean curvature ``kappa`` =
total turn / L_m), the right clamp's x free, every limit off; where does the intrados
lock?

    .venv/bin/python docs/tools/bending_prototype.py

Measured in session 5: with the scales on the intrados the first contact comes at
kappa = 0.0220 1/mm (steps of 0.0005). The closed form: the 7 gaps (5 between scales,
one at each clamp) carry the whole turn, so each turns kappa L_m / 7, and a gap of d
closes at d / (t + t_m / 2) = 0.15625 rad, so kappa = 7 x 0.15625 / 50 = 0.021875. The
first contact lies within that step. Before contact M / kappa = 147 N mm^2: the bare
EI = 10.29 scaled by L_m / (7 d) = 14.29, as rigid bonded segments give. On the extrados
no contact up to kappa = 0.06. Not a study yet: no result type, no files, no CLI. The
model needs the right clamp's x among the free DOFs and its layout cache rebuilt (as
``model.load.with_dead_load`` does); the moment's sign convention is still to settle.
"""
import numpy as np
import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.model.energy import evaluate, energy
from scaledskin.solve.problem import Problem
from scaledskin.solve.path import follow_path
from scaledskin.solve.newton import SolverSettings

def bending(design, to, steps, sign=1.0):
    import dataclasses
    from scaledskin.model.tangent import LayoutCache
    model = build_model(design)
    driven0 = model.driven_dof
    free0 = np.sort(np.append(model.free_dofs, driven0))
    model = dataclasses.replace(model, free_dofs=free0,
                                layouts=LayoutCache(free0, model.n_dof, [s.dofs for s in model.elements]))
    clamps = [b for b in model.bodies if b.is_clamp and not b.polygons]
    left, right = clamps[0], clamps[-1]
    driven = model.driven_dof
    free = np.union1d(model.free_dofs, [driven])
    fixed = np.setdiff1d(np.arange(model.n_dof), free)
    L = design.membrane.length
    def prescribe(q, t):
        q = q.copy(); q[fixed] = model.q_ref[fixed]
        q[left.dofs[2]] = model.q_ref[left.dofs[2]] - sign * t * L / 2
        q[right.dofs[2]] = model.q_ref[right.dofs[2]] + sign * t * L / 2
        return q
    imperf = np.where(np.arange(model.n_dof) % 3 == 1, model.q_ref, 0.0)
    problem = Problem(evaluate=lambda q, h=True: evaluate(model, q, h), energy=lambda q: energy(model, q),
                      prescribe=prescribe, free=free, scale=model.dof_scale, energy_scale=model.energy_scale,
                      bias=lambda q: imperf, parameter_scale=1.0 / L)
    targets = np.linspace(0.0, to, steps + 1)
    path = follow_path(problem, model.q_ref, targets, SolverSettings())
    k = np.array([p.t for p in path.points])
    m = np.array([-sign * p.evaluation.gradient[right.dofs[2]] for p in path.points])
    n = np.array([len(getattr(p.evaluation, "contacts", ()) or ()) if hasattr(p.evaluation, "contacts") else p.contacts for p in path.points])
    return model, path, k, m, n

d = scaledskin.load_design("examples/paper_experiment.toml")
off = d.model_copy(update={"limits": d.limits.model_copy(update={"membrane_strain": float("inf"), "bond_stress_star": float("inf")})})
for sign in (1.0, -1.0):
    model, path, k, m, n = bending(off, 0.06, 120, sign)
    first = next((i for i in range(len(n)) if n[i] > 0), None)
    print("sign", sign, path.status, path.message[:80], "states", len(k))
    print("  first contact at kappa", k[first] if first is not None else None, "moment there", m[first] if first is not None else None)
    print("  k, M samples", [(round(a, 4), round(b, 2), c) for a, b, c in zip(k[::10], m[::10], n[::10])])
t, tm, gap, gaps, length = 2.5, 1.4, 0.5, 7, 50.0
turn = gap / (t + tm / 2)  # the rotation at which one gap closes, rad
print("closed form: a gap closes at", turn, "rad; the", gaps, "gaps carry the whole turn:",
      "kappa =", gaps * turn / length)

"""Gaits: outputs, gains and initial states that walk, as plain data, and the search
that found them.

* ``thesis3`` -- the thesis's own settings: dof 3, thesis convention and constants
  (2.132), outputs (2.113), the printed K (2.134), q0 and dq0 of section 3.5.  As
  printed, the swing foot starts under the ground (errata 5); with the thesis's impact
  rule y_end <= 0 (2.75) the first impact fires at t = 0 and the robot then shuffles
  with steps exactly as long as the dead zone.
* ``walk3`` -- dof 3, physical convention, the three-link biped of Grizzle et al. 2001
  (:data:`presets.THREE_LINK`) with Bezier virtual constraints: torso held, swing leg
  mirroring the stance leg and leading it in the second half of the step.
* ``rabbit5`` -- dof 5, physical, RABBIT: stance knee straight, swing thigh leading,
  swing knee bent mid-step for clearance, torso held.

How they were found: :func:`find_gait` (one call reproduces the search).  The Bezier
coefficients come from a few shape parameters (step angle, torso lean, knee bend), the
swing foot's clearance is checked along the constraint surface, and a scan over the
torso lean keeps the gait whose period-one limit cycle (Newton on the return map) has
the smallest Poincare spectral radius.
"""
from __future__ import annotations

import copy

import numpy as np

from .outputs import VirtualConstraints, bezier, bezier_outputs, thesis_outputs
from .presets import PRESETS

PI = np.pi


def _alpha3(a, torso, lead):
    alpha = bezier_outputs(3, step_angle=a, torso=torso, degree=4).alpha
    alpha[1, 3] -= lead                 # lead the mirror law late in the step: the foot lifts
    return alpha


def _alpha5(a, torso):
    alpha = bezier_outputs(5, step_angle=a, torso=torso, degree=5).alpha
    alpha[1] = [PI + a, PI + a - 0.2, PI - a - 0.15, PI - a - 0.1, PI - a - 0.05, PI - a]
    alpha[2] = [0.0, 0.6, 0.9, 0.6, 0.2, 0.0]          # swing knee: bend early, land straight
    return alpha


def design_outputs(dof, step_angle, torso, lead=0.05):
    """Bezier virtual constraints from shape parameters (see the module docstring)."""
    out = bezier_outputs(dof, step_angle=step_angle, torso=torso, degree=4 if dof == 3 else 5)
    out.alpha = _alpha3(step_angle, torso, lead) if dof == 3 else _alpha5(step_angle, torso)
    return out


def outputs_to_data(out):
    return {"kind": "bezier", "H0": out.H0.tolist(), "alpha": out.alpha.tolist(),
            "c": out.c.tolist(), "theta0": out.theta0, "theta_start": out.theta_start,
            "theta_end": out.theta_end, "names": list(out.names)}


def outputs_from_data(d, dof):
    if d["kind"] == "thesis":
        return thesis_outputs(dof, d.get("refs"))
    return VirtualConstraints(np.array(d["H0"]), np.array(d["alpha"]), c=np.array(d["c"]),
                              theta0=d.get("theta0", 0.0), theta_start=d["theta_start"],
                              theta_end=d["theta_end"], names=d.get("names", []))


def on_constraints(out, q, theta_dot):
    """A velocity on the constraint surface (H dq = 0) with phase rate theta_dot."""
    A = np.vstack([out.H(q), out.c])
    return np.linalg.solve(A, np.r_[np.zeros(out.m), theta_dot])


def post_impact_pose(dof, step_angle, torso):
    """Legs spread by 2 step_angle, both feet on the ground, torso at its lean."""
    a = step_angle
    if dof == 3:
        return np.array([PI - a - torso, PI + a - torso, torso])
    return np.array([0.0, PI - a - torso, PI + a - torso, 0.0, torso])


def clearance(model, out, x_dead=0.0, samples=41):
    """Lowest swing-foot height along the constraint surface for s in (0.05, 0.95)
    while the foot is ahead of the dead zone (x > x_dead), and the profile (s, foot x,
    foot y) -- a kinematic check, no simulation.  (A straight leg must scuff while the
    legs pass each other; that part is the dead zone's.)"""
    A = np.vstack([out.H0, out.c])
    prof = []
    for s in np.linspace(0, 1, samples):
        th = out.theta_start + s * (out.theta_end - out.theta_start)
        q = np.linalg.solve(A, np.r_[bezier(out.alpha, s)[0], th - out.theta0])
        prof.append((s, *model.swing_foot(q)))
    prof = np.array(prof)
    inner = prof[(prof[:, 0] > 0.05) & (prof[:, 0] < 0.95) & (prof[:, 1] > x_dead)]
    return (float(inner[:, 2].min()) if len(inner) else float("inf")), prof


GAITS = {
    "thesis3": {
        "dof": 3, "convention": "thesis", "params": "thesis3",
        "outputs": {"kind": "thesis"},
        "zmax": [0.1, 1.0, 0.5, 1.0], "vmax": [20.0, 20.0], "K": "thesis",
        "u_max": None, "impact_rule": "contact",
        "q0": PRESETS["thesis3"]["q0"], "dq0": PRESETS["thesis3"]["dq0"],
        "how": "the thesis's settings as printed: (2.113), (2.134), section 3.5",
    },
    "thesis5": {
        "dof": 5, "convention": "thesis", "params": "thesis5",
        "outputs": {"kind": "thesis"},
        "zmax": [0.1, 1.0] * 4, "vmax": [20.0] * 4, "u_max": None, "impact_rule": "contact",
        "q0": PRESETS["thesis5"]["q0"], "dq0": [0.27, 0.0, 0.0, 0.0, 0.0],
        "how": "the thesis's dof-5 outputs (2.116) with our references (the thesis "
               "prints none); the thesis's own dof 5 never walked (chapter 4)",
    },
    "walk3": {
        "dof": 3, "convention": "physical", "params": "threelink",
        "design": {"step_angle": 0.3, "torso": 0.2, "lead": 0.05, "theta_dot": 1.0},
        "zmax": [0.1, 1.0, 0.1, 1.0], "vmax": [20.0, 20.0], "u_max": None,
        "how": "find_gait(3): Bezier constraints from step angle 0.3 rad, torso lean "
               "scanned, swing leg leading by 0.05 rad late in the step",
    },
    "rabbit5": {
        "dof": 5, "convention": "physical", "params": "rabbit",
        "design": {"step_angle": 0.25, "torso": 0.25, "theta_dot": 1.0},
        "zmax": [0.1, 1.0] * 4, "vmax": [20.0] * 4, "u_max": None,
        "how": "find_gait(5): Bezier constraints from step angle 0.25 rad, knee bend "
               "0.9 rad mid-step, torso lean scanned",
    },
}


def gait(name):
    """A deep copy of a gait preset, with its outputs and initial state filled in."""
    try:
        g = copy.deepcopy(GAITS[name])
    except KeyError:
        raise ValueError(f"unknown gait {name!r}: choose from {sorted(GAITS)}") from None
    g["name"] = name
    if "design" in g:
        d = g["design"]
        out = design_outputs(g["dof"], d["step_angle"], d["torso"], d.get("lead", 0.05))
        g.setdefault("outputs", outputs_to_data(out))
        q0 = post_impact_pose(g["dof"], d["step_angle"], d["torso"])
        g.setdefault("q0", q0.tolist())
        g.setdefault("dq0", on_constraints(out, q0, d["theta_dot"]).tolist())
    return g


def build(name_or_gait, **changes):
    """A :class:`~biped_course.simulate.Walker` for a gait (name or dict); keyword
    changes override the gait's entries (params, u_max, zmax, vmax, ...)."""
    from . import lqr
    from .numeric import numeric_model
    from .simulate import Walker
    g = gait(name_or_gait) if isinstance(name_or_gait, str) else copy.deepcopy(name_or_gait)
    g.update(changes)
    params = g["params"]
    params = PRESETS[params]["params"] if isinstance(params, str) else params
    model = numeric_model(g["dof"], params, coords="shape", convention=g["convention"])
    out = outputs_from_data(g["outputs"], g["dof"])
    K = lqr.THESIS_K if g.get("K") == "thesis" else (
        np.asarray(g["K"]) if g.get("K") is not None else
        lqr.design(out.relative_degree, g["zmax"], g["vmax"]).K)
    w = Walker(model, out, K, u_max=g.get("u_max"), impact_rule=g.get("impact_rule", "crossing"),
               name=g.get("name", ""))
    w.gait = g
    return w


def walk(name="walk3", steps=10, **kw):
    """Walk a gait preset from its initial state: ``walk('rabbit5', 100)``."""
    w = build(name)
    return w.walk(steps, w.gait["q0"], w.gait["dq0"], **kw)


def find_gait(dof, torsos=None, warmup=20, **design):
    """Reproduce the search behind ``walk3`` (dof 3) and ``rabbit5`` (dof 5).

    For each torso lean in ``torsos``: build the Bezier constraints, check the swing
    foot clears the ground, walk ``warmup`` steps from a post-impact state on the
    constraints, then find the period-one fixed point by Newton on the return map.
    Returns a list of dicts (torso, walked, fixed point, eigenvalues, period, speed),
    best (smallest spectral radius) first."""
    from .poincare import fixed_point
    name = "walk3" if dof == 3 else "rabbit5"
    base = gait(name)
    d = dict(base["design"])
    d.update(design)
    torsos = torsos if torsos is not None else np.linspace(0.1, 0.3, 5)
    results = []
    for torso in torsos:
        out = design_outputs(dof, d["step_angle"], float(torso), d.get("lead", 0.05))
        q0 = post_impact_pose(dof, d["step_angle"], float(torso))
        g = dict(base, outputs=outputs_to_data(out), q0=q0.tolist(),
                 dq0=on_constraints(out, q0, d["theta_dot"]).tolist())
        w = build(g)
        low, _ = clearance(w.model, out, w.x_dead)
        row = {"torso": float(torso), "clearance": low}
        r = w.walk(warmup, g["q0"], g["dq0"])
        row["walked"] = r.n_steps
        if r.n_steps == warmup and low > -1e-9:
            fp = fixed_point(w.hybrid_system(), r.x_final)
            row.update(fixed_point=fp.x, eigenvalues=fp.eigenvalues,
                       spectral_radius=fp.spectral_radius, period=fp.period, speed=fp.speed)
        results.append(row)
    return sorted(results, key=lambda r: r.get("spectral_radius", np.inf))

"""Invariants of the derived models, both conventions, both coordinate systems."""
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import biped_course as bc
from biped_course.model.kinematics import conversion, dh_chain, relabelling
from conftest import random_params

MODELS = [(3, "thesis", "shape"), (3, "physical", "shape"), (5, "physical", "shape"),
          (5, "thesis", "shape"), (3, "physical", "relative"), (5, "physical", "relative"),
          (2, "physical", "relative"), (4, "physical", "relative"), (7, "physical", "relative")]


def mass_matrix_from_coms(sym, num, q, eps=1e-6):
    """D(q) from its definition, without the package's mass-matrix code:
    sum_i m_i Jc_i' Jc_i + J_i Jw_i' Jw_i, with Jc_i the Jacobian of link i's CoM
    (central differences of num.com) and Jw_i that of its angular velocity: the
    gradient of the link's orientation psi (physical convention) or, in the thesis's
    convention (2.3)-(2.6), the unit vector of q_i."""
    n = num.dof
    Jc = np.empty((len(num.masses), 2, n))
    for k in range(n):
        e = np.zeros(n)
        e[k] = eps
        Jc[:, :, k] = (num.com(q + e) - num.com(q - e)) / (2 * eps)
    D = np.zeros((n, n))
    for i, lk in enumerate(sym.chain.links):
        if sym.convention == "physical":
            Jw = np.array([float(sp.diff(lk.psi, qi)) for qi in sym.q])
        else:
            Jw = np.eye(n)[lk.index - 1]
        D += num.masses[i] * Jc[i].T @ Jc[i] + num.inertias[i] * np.outer(Jw, Jw)
    return D


def leg_swap(num):
    """Point i after an impact is point swap[i] before (the legs trade labels)."""
    sw = num.swing_foot_index
    return list(range(sw, -1, -1)) + list(range(sw + 1, num.positions(np.zeros(num.dof)).shape[0]))


def standing_state(rng, num):
    """A random state near an upright pose (swing leg hanging), in the model's coords."""
    n = num.dof
    if num.coords == "shape":
        k = (n - 1) // 2
        q = np.zeros(n)
        q[k - 1] = np.pi                     # stance thigh points down from the hip
        q[k] = np.pi                         # swing thigh too
        q += rng.normal(scale=0.3, size=n)
    else:
        q = rng.normal(scale=0.3, size=n)
        q[0] += np.pi / 2
        q[n // 2 if n % 2 == 0 else (n - 1) // 2] += np.pi
    return q, rng.normal(scale=1.0, size=n)


@pytest.fixture(scope="module", params=MODELS, ids=lambda m: f"dof{m[0]}-{m[1]}-{m[2]}")
def model(request):
    dof, conv, coords = request.param
    sym = bc.derive(dof, convention=conv, coords=coords)
    num = sym.numeric(random_params(np.random.default_rng(dof), dof, conv))
    return sym, num


def test_D_symmetric_positive_definite(model, rng):
    sym, num = model
    for _ in range(20):
        q, _dq = standing_state(rng, num)
        q = q + rng.normal(scale=2.0, size=num.dof)          # any pose at all
        D = num.D(q)
        assert np.allclose(D, D.T, atol=0, rtol=1e-14)
        assert np.linalg.eigvalsh(D).min() > 0


def test_Ddot_minus_2C_is_skew(model, rng):
    sym, num = model
    Ddot = sum((sym.D.diff(qi) * dqi for qi, dqi in zip(sym.q, sym.dq)), sp.zeros(sym.dof))
    f = sp.lambdify([list(sym.q), list(sym.dq), list(sym.params.values())], Ddot - 2 * sym.C)
    p = [num.params[k] for k in sym.params]
    for _ in range(10):
        q, dq = rng.normal(size=sym.dof) * 2, rng.normal(size=sym.dof)
        S = np.array(f(q, dq, p), float)
        assert np.abs(S).max() > 1e-6                 # a real matrix ...
        np.testing.assert_allclose(S, -S.T, atol=1e-12)   # ... that is skew


def test_compiled_D_and_h_equal_the_symbolic_ones(model, rng):
    """The compiled D, h use the planar structure A' M(psi) A + D0; sym.D, sym.C, sym.G
    come from the mass-matrix assembly: they must agree."""
    sym, num = model
    args = [list(sym.q), list(sym.dq), list(sym.params.values())]
    fD = sp.lambdify(args, sym.D)
    fh = sp.lambdify(args, sym.C * sym.dq + sym.G)
    p = [num.params[k] for k in sym.params]
    for _ in range(5):
        q, dq = rng.normal(size=sym.dof) * 2, rng.normal(size=sym.dof)
        np.testing.assert_allclose(num.D(q), np.array(fD(q, dq, p), float), atol=1e-12)
        np.testing.assert_allclose(num.h(q, dq), np.array(fh(q, dq, p), float).ravel(),
                                   atol=1e-11)


def test_h_is_C_dq_plus_G(model, rng):
    sym, num = model
    q, dq = rng.normal(size=sym.dof), rng.normal(size=sym.dof)
    np.testing.assert_allclose(num.h(q, dq), num.C(q, dq) @ dq + num.G(q), atol=1e-12)


def test_kinetic_energy_is_quadratic_form_of_D(model, rng):
    sym, num = model
    q, dq = rng.normal(size=sym.dof), rng.normal(size=sym.dof)
    Ek, Ep = num.energies(q, dq)
    assert Ek == pytest.approx(0.5 * dq @ num.D(q) @ dq, rel=1e-12)


def test_energy_conserved_in_unforced_swing(model, rng):
    sym, num = model
    q0, dq0 = standing_state(rng, num)

    def f(t, x):
        n = num.dof
        return np.concatenate([x[n:], num.accel(x[:n], x[n:])])

    sol = solve_ivp(f, (0, 2.0), np.concatenate([q0, dq0]), method="DOP853",
                    rtol=1e-12, atol=1e-12, dense_output=False)
    assert sol.success
    n = num.dof
    E = np.array([num.energy(x[:n], x[n:]) for x in sol.y.T])
    Ek0, Ep0 = num.energies(q0, dq0)
    scale = abs(Ek0) + abs(Ep0)
    assert np.ptp(sol.y[0]) > 0.05                    # it really moved
    assert np.abs(E - E[0]).max() / scale < 1e-8


def test_cog_is_mass_weighted_mean(model, rng):
    sym, num = model
    q = rng.normal(size=sym.dof)
    com = num.com(q)
    np.testing.assert_allclose(num.cog(q), num.masses @ com / num.masses.sum(), atol=1e-14)


def impact_pose(num):
    """A pre-impact pose: both feet on the ground, legs spread symmetrically."""
    n = num.dof
    if num.coords == "shape":
        k = (n - 1) // 2
        q = np.zeros(n)
        a = 0.3
        q[n - 1] = 0.1
        q[k - 1] = np.pi - a - q[n - 1]       # stance thigh (leg) orientation pi - a
        q[k] = np.pi + a - q[n - 1]
        return q
    # relative chain of straight legs
    q = np.zeros(n)
    q[0] = np.pi / 2 - 0.3
    q[n // 2 if n % 2 == 0 else (n - 1) // 2] = -np.pi + 0.6
    return q


@pytest.mark.parametrize("dof,conv,coords", [(3, "physical", "shape"), (5, "physical", "shape"),
                                             (4, "physical", "relative"),
                                             (3, "physical", "relative")])
def test_impact_invariants(dof, conv, coords, rng):
    num = bc.derive(dof, convention=conv, coords=coords).numeric()
    q = impact_pose(num)
    assert abs(num.swing_foot(q)[1]) < 1e-12               # both feet on the ground
    dq = rng.normal(size=dof)
    res = num.impact(q, dq)
    qp, dqp, F = res
    dqI = res.dq_extended
    n = dof
    # the swing foot stops: J dq_I+ = 0 (2.65)
    np.testing.assert_allclose(num.J_end(q) @ dqI, 0, atol=1e-12)
    # momentum balance (2.63)
    np.testing.assert_allclose(num.Di(q) @ dqI - num.Di(q) @ np.r_[dq, 0, 0],
                               num.J_end(q).T @ F, atol=1e-12)
    # angular momentum about the impact point is unchanged
    pc = num.swing_foot(q)
    L0 = num.angular_momentum(q, dq, about=pc)
    L1 = num.angular_momentum(q, dqI[:n], about=pc, base_velocity=dqI[n:])
    assert L1 == pytest.approx(L0, abs=1e-12 * max(1, abs(L0)))
    # ... and in the relabelled coordinates, about the new stance foot (the origin)
    L2 = num.angular_momentum(qp, dqp)
    assert L2 == pytest.approx(L0, abs=1e-11 * max(1, abs(L0)))
    # the new state is the same robot: positions relative to the new stance foot
    pos_old = num.positions(q) - pc
    pos_new = num.positions(qp)
    assert np.allclose(np.sort(pos_old.round(9), axis=0), np.sort(pos_new.round(9), axis=0))
    # point by point: new point i is old point swap[i]
    np.testing.assert_allclose(pos_new, pos_old[leg_swap(num)], atol=1e-12,
                               err_msg="positions after the relabelling vs the leg swap")
    Fx, Fy = F
    assert res.friction_ratio == (abs(Fx / Fy) if Fy > 0 else np.inf)
    # the impulse by a different algorithm: eliminate the velocity from (2.66)-(2.67),
    # dq+ = dq- + Di^-1 J' F and J dq+ = 0, so F = -(J Di^-1 J')^-1 J dq-
    Di, J = num.Di(q), num.J_end(q)
    dq_minus = np.r_[dq, 0.0, 0.0]
    F_ref = -np.linalg.solve(J @ np.linalg.solve(Di, J.T), J @ dq_minus)
    np.testing.assert_allclose(F, F_ref, rtol=1e-9, atol=1e-12, err_msg="impulse F vs Schur complement")
    np.testing.assert_allclose(dqI, dq_minus + np.linalg.solve(Di, J.T @ F_ref), atol=1e-10,
                               err_msg="post-impact velocity vs Schur complement")
    ratio = abs(F_ref[0] / F_ref[1]) if F_ref[1] > 0 else np.inf
    assert res.friction_ratio == pytest.approx(ratio, rel=1e-9), \
        f"friction ratio {res.friction_ratio} vs |Fx/Fy| of the independent impulse {ratio}"


def test_impact_F_pushes_up_for_a_falling_foot():
    num = bc.derive(3).numeric()
    q = impact_pose(num)
    # legs scissoring, the robot moving forward and the swing foot coming down
    res = num.impact(q, np.array([0.0, 0.0, -1.0]))
    assert res.F[1] > 0
    assert res.friction_ratio == pytest.approx(abs(res.F[0] / res.F[1]))
    # momentum balance (2.63), solved for F by least squares from the velocity jump
    Di, J = num.Di(q), num.J_end(q)
    jump = Di @ (res.dq_extended - np.r_[0.0, 0.0, -1.0, 0.0, 0.0])
    F_bal = np.linalg.lstsq(J.T, jump, rcond=None)[0]
    np.testing.assert_allclose(J.T @ F_bal, jump, atol=1e-12)
    assert F_bal[1] > 0, f"the ground must push up: F = {F_bal}"
    assert res.friction_ratio == pytest.approx(abs(F_bal[0] / F_bal[1]), rel=1e-9), \
        f"friction ratio {res.friction_ratio} vs momentum balance {abs(F_bal[0] / F_bal[1])}"
    # an impulse that stops the landing foot of a falling robot is finite and not zero
    assert 0 < res.friction_ratio < np.inf


@pytest.mark.parametrize("dof,coords", [(3, "shape"), (5, "shape"), (3, "relative"),
                                        (5, "relative"), (2, "relative"), (6, "relative")])
def test_relabelling_twice_is_identity(dof, coords, rng):
    Q, Pi = relabelling(dof, coords)
    assert Q * Q == sp.eye(dof)
    twice = Q * Pi + Pi
    for v in twice:
        assert sp.simplify(sp.Mod(v, 2 * sp.pi)) == 0
    num = bc.derive(dof, coords=coords).numeric()
    q, dq = rng.normal(size=dof), rng.normal(size=dof)
    q2, dq2 = num.relabel(*num.relabel(q, dq))
    np.testing.assert_allclose(np.angle(np.exp(1j * (q2 - q))), 0, atol=1e-12)
    np.testing.assert_allclose(dq2, dq, atol=1e-14)


@pytest.mark.parametrize("dof", [3, 5])
def test_relative_and_shape_same_robot(dof, rng):
    params = random_params(rng, dof)
    s = bc.derive(dof, coords="shape").numeric(params)
    r = bc.derive(dof, coords="relative").numeric(params)
    R, _ = conversion(dof)
    R = np.array(R, float)
    for _ in range(5):
        qs, dqs = rng.normal(size=dof) * 2, rng.normal(size=dof)
        qr, dqr = bc.shape2rel(qs), R @ dqs
        np.testing.assert_allclose(r.positions(qr), s.positions(qs), atol=1e-12)
        assert r.energies(qr, dqr)[0] == pytest.approx(s.energies(qs, dqs)[0], rel=1e-12)
        assert r.energy(qr, dqr) == pytest.approx(s.energy(qs, dqs), rel=1e-12)
        np.testing.assert_allclose(np.angle(np.exp(1j * (bc.rel2shape(qr) - qs))), 0, atol=1e-12)
        # the same motors: equal generalized forces do equal work
        u = rng.normal(size=dof - 1)
        assert dqr @ (r.B @ u) == pytest.approx(dqs @ (s.B @ u), rel=1e-12)


def test_conversion_matches_printed_dof5():
    """(2.25)-(2.26), except R[3,3]: the printed +1 contradicts the printed p4 of (2.24)."""
    R, phi = conversion(5)
    printed_R = sp.Matrix([[-1, -1, 0, 0, -1], [1, 0, 0, 0, 0], [0, 1, -1, 0, 0],
                           [0, 0, 0, 1, 0], [0, 1, 0, 0, 0]])
    printed_phi = [-sp.pi / 2, 0, sp.pi, 0, -sp.pi]
    diff = R - printed_R
    assert [(i, j) for i in range(5) for j in range(5) if diff[i, j] != 0] == [(3, 3)]
    assert R[3, 3] == -1
    for a, b in zip(phi, printed_phi):
        assert sp.Mod(a - b, 2 * sp.pi) == 0


def test_dh_chain_gives_the_relative_positions(rng):
    """Forward kinematics by DH matrices (2.15)-(2.21) equals the model's p_i."""
    dof = 5
    num = bc.derive(dof, coords="relative").numeric()
    q = rng.normal(size=dof)
    ls = [num.params[f"l{i}"] for i in range(1, 5)]
    H = dh_chain(ls, list(q[:4]))
    pts = [np.array(Hi[:2, 3], dtype=float).ravel() for Hi in H]
    np.testing.assert_allclose(np.array(pts), num.positions(q)[:5], atol=1e-12)


@pytest.mark.parametrize("dof", [3, 5])
def test_against_lagranges_method(dof, rng):
    """An independent derivation (sympy.physics.mechanics) in DH coordinates."""
    from biped_course.model.reference import lagranges_method_model
    q, dq, P, M, F = lagranges_method_model(dof)
    params = random_params(rng, dof)
    num = bc.derive(dof, coords="relative").numeric(params)
    fM = sp.lambdify([q, dq, [P[k] for k in params]], M)
    fF = sp.lambdify([q, dq, [P[k] for k in params]], F)
    pv = list(params.values())
    for _ in range(5):
        qs, dqs = rng.normal(size=dof) * 2, rng.normal(size=dof)
        np.testing.assert_allclose(np.array(fM(qs, dqs, pv), float), num.D(qs), atol=1e-12)
        np.testing.assert_allclose(np.array(fF(qs, dqs, pv), float).ravel(),
                                   -num.h(qs, dqs), atol=1e-11)


def test_physical_B_acts_on_relative_angles():
    """errata 6: hip motors act on q1 and q2 (legs relative to the torso)."""
    assert bc.derive(3).B == sp.Matrix([[1, 0], [0, 1], [0, 0]])
    assert bc.derive(5).B == sp.Matrix.vstack(sp.eye(4), sp.zeros(1, 4))
    assert bc.derive(3, convention="thesis").B == sp.Matrix([[0, 0], [1, 0], [0, 1]])


def test_thesis_and_physical_agree_where_they_should():
    """The stance leg's CoM p1/2 is its midpoint: with the swing leg and torso massless
    in translation... simplest check: the physical model differs from the thesis one."""
    t = bc.derive(3, convention="thesis").numeric()
    p = bc.derive(3).numeric()
    q = np.array([0.93, 0.84, 0.16]) * np.pi
    assert not np.allclose(t.D(q), p.D(q))
    # the actual values: each D from the CoM velocities and link rotations
    Dt = mass_matrix_from_coms(bc.derive(3, convention="thesis"), t, q)
    Dp = mass_matrix_from_coms(bc.derive(3), p, q)
    np.testing.assert_allclose(t.D(q), Dt, atol=1e-7, err_msg="thesis-convention D vs CoMs")
    np.testing.assert_allclose(p.D(q), Dp, atol=1e-7, err_msg="physical D vs CoMs")
    # thesis (2.39): D(2,2) = m1 l1^2 / 4 + J1, constant
    P = t.params
    assert t.D(q)[1, 1] == pytest.approx(P["m1"] * P["l1"] ** 2 / 4 + P["J1"], rel=1e-12)
    # physical: the swing leg about the hip, m2 c2^2 + J2
    P = p.params
    assert p.D(q)[1, 1] == pytest.approx(P["m2"] * P["c2"] ** 2 + P["J2"], rel=1e-12)
    # both put the CoM of the stance leg at its middle
    np.testing.assert_allclose(t.com(q)[0], p.com(q)[0])
    np.testing.assert_allclose(t.com(q)[0], t.positions(q)[1] / 2)


# ---------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,match", [
    (dict(dof=1), "dof"), (dict(dof="3"), "dof"), (dict(dof=2.5), "dof"),
    (dict(dof=4, coords="shape"), "shape"), (dict(dof=3, coords="polar"), "coords"),
    (dict(dof=3, convention="newton"), "convention"),
])
def test_derive_rejects(kwargs, match):
    with pytest.raises(ValueError, match=match):
        bc.derive(**kwargs)


@pytest.mark.parametrize("change,match", [
    ({"m1": -1.0}, "m1.*mass"), ({"l2": 0.0}, "l2.*length"), ({"J3": -0.1}, "J3.*inertia"),
    ({"c1": 1.5}, "c1.*outside"), ({"c2": -0.1}, "c2.*outside"), ({"M1": 1.0}, "unknown.*M1"),
    ({"g": float("nan")}, "g.*finite"), ({"m2": "heavy"}, "m2.*number"),
])
def test_numeric_rejects_bad_params(change, match):
    params = bc.preset("physical3")["params"]
    params.update(change)
    with pytest.raises(ValueError, match=match):
        bc.derive(3).numeric(params)


def test_numeric_reports_missing_params():
    with pytest.raises(ValueError, match="missing.*m3"):
        bc.derive(3).numeric({"l1": 1, "m1": 1, "J1": 1, "l2": 1, "m2": 1, "J2": 1,
                              "l3": 1, "J3": 1, "g": 9.81})


def test_thesis_convention_rejects_unequal_legs():
    params = bc.preset("thesis3")["params"]
    bc.derive(3, convention="thesis").numeric({**params, "l2": 1.0})   # equal: fine
    with pytest.raises(ValueError, match="l2.*differs"):
        bc.derive(3, convention="thesis").numeric({**params, "l2": 0.8})


@pytest.mark.parametrize("call", ["D", "G", "positions", "cog", "impact_q", "impact_dq",
                                  "nan"])
def test_state_of_wrong_length(call):
    num = bc.derive(3).numeric()
    ok = np.zeros(3)
    expected = {"impact_q": r"^q has shape \(4,\), expected \(3,\)",
                "impact_dq": r"^dq has shape \(2,\), expected \(3,\)",
                "nan": r"^q contains NaN or inf"}.get(call, r"^q has shape \(5,\), expected \(3,\)")
    with pytest.raises(ValueError, match=expected):
        if call == "impact_q":
            num.impact(np.zeros(4), ok)
        elif call == "impact_dq":
            num.impact(ok, np.zeros(2))
        elif call == "nan":
            num.D([0, np.nan, 0])
        else:
            getattr(num, call)(np.zeros(5))


# ---------------------------------------------------------------------------
# caching and code generation
# ---------------------------------------------------------------------------
def test_derive_is_cached_in_memory():
    assert bc.derive(5) is bc.derive(5)


def test_with_params_does_not_rederive(rng):
    num = bc.derive(3).numeric()
    heavier = num.with_params(m3=2 * num.params["m3"])
    q = rng.normal(size=3)
    assert heavier.dyn is num.dyn
    assert not np.allclose(heavier.D(q), num.D(q))
    # D is linear in m3, and the added mass moves with the torso's CoM: the change is
    # m3 Jc' Jc with Jc the Jacobian of the torso CoM (central differences)
    m3 = num.params["m3"]
    eps = 1e-6
    torso = num.link_names.index("torso")
    Jc = np.column_stack([(num.com(q + eps * e)[torso] - num.com(q - eps * e)[torso]) / (2 * eps)
                          for e in np.eye(3)])
    np.testing.assert_allclose(heavier.D(q) - num.D(q), m3 * Jc.T @ Jc, atol=1e-8,
                               err_msg="D(2 m3) - D(m3) vs m3 Jc' Jc")
    triple = num.with_params(m3=3 * m3)
    np.testing.assert_allclose(triple.D(q) - num.D(q), 2 * (heavier.D(q) - num.D(q)),
                               atol=1e-12, err_msg="D is not linear in m3")
    np.testing.assert_allclose(num.D(q), mass_matrix_from_coms(bc.derive(3), num, q), atol=1e-7)


def test_fresh_process_loads_from_disk_without_sympy(tmp_path):
    bc.numeric_model(5)          # make sure the cache is written
    code = ("import sys, biped_course as bc\n"
            "m = bc.numeric_model(5)\n"
            "assert 'sympy' not in sys.modules, 'the cached model re-derived'\n"
            "print(m.D([0.1, 3.0, 3.2, -0.2, 0.1])[0, 0])\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    ref = bc.numeric_model(5).D([0.1, 3.0, 3.2, -0.2, 0.1])[0, 0]
    assert float(out.stdout) == pytest.approx(ref, rel=1e-15)
    # and the value is right: D from the CoM velocities and link rotations
    indep = mass_matrix_from_coms(bc.derive(5), bc.numeric_model(5), np.array([0.1, 3.0, 3.2, -0.2, 0.1]))
    assert float(out.stdout) == pytest.approx(indep[0, 0], abs=1e-7), \
        f"D[0, 0] from disk {out.stdout} vs from the CoMs {indep[0, 0]}"


def test_generated_modules_are_standalone(tmp_path, rng):
    from biped_course.control.outputs import thesis_outputs
    sym = bc.derive(5)
    files = sym.generate(tmp_path, outputs=thesis_outputs(5))
    assert {f.name for f in files} == {"dynamics.py", "kinematics.py", "impact.py",
                                       "outputs.py", "model.tex"}
    num = sym.numeric()
    q, dq = rng.normal(size=5), rng.normal(size=5)
    code = ("import sys, json, importlib.util\n"
            "sys.path = [p for p in sys.path if 'biped_course' not in p]\n"
            "spec = importlib.util.spec_from_file_location('dyn', sys.argv[1])\n"
            "dyn = importlib.util.module_from_spec(spec); spec.loader.exec_module(dyn)\n"
            "p = [json.loads(sys.argv[2])[k] for k in dyn.PARAM_NAMES]\n"
            "print(json.dumps(dyn.h(json.loads(sys.argv[3]), json.loads(sys.argv[4]), p).tolist()))\n"
            "assert 'biped_course' not in sys.modules and 'sympy' not in sys.modules\n")
    import json
    out = subprocess.run([sys.executable, "-I", "-c", code, str(tmp_path / "dynamics.py"),
                          json.dumps(num.params), json.dumps(q.tolist()), json.dumps(dq.tolist())],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    np.testing.assert_allclose(json.loads(out.stdout), num.h(q, dq), rtol=1e-14)
    # against sympy's own evaluation of h = C dq + G, not generated code
    fh = sp.lambdify([list(sym.q), list(sym.dq), list(sym.params.values())], sym.C * sym.dq + sym.G)
    h_ref = np.array(fh(q, dq, [num.params[k] for k in sym.params]), float).ravel()
    np.testing.assert_allclose(json.loads(out.stdout), h_ref, rtol=1e-10, atol=1e-10,
                               err_msg="h from the standalone dynamics.py vs sympy lambdify")
    # the outputs module gives the controller's Lie derivatives
    from biped_course.model.cache import load_module
    from biped_course.control.controller import Controller
    from biped_course.control.outputs import thesis_outputs
    outm = load_module(tmp_path / "outputs.py", "gen_outputs_test")
    lie = outm.lie(q, dq, num.D(q), num.h(q, dq), num.B)
    ref = Controller(num, thesis_outputs(5), np.zeros((4, 8))).lie(q, dq)
    for a, b in zip(lie, ref):
        np.testing.assert_allclose(a, b, atol=1e-12)
    tex = (tmp_path / "model.tex").read_text()
    assert "\\cos" in tex and "D =" in tex
    # every entry of D, printed by sympy, is in the file
    for i in range(5):
        for j in range(5):
            assert sp.latex(sym.D[i, j]) in tex, f"model.tex lacks D[{i}, {j}]"
    # the generated lie() with a hand case: the thesis's dof-5 outputs are linear, so
    # y = H0 q - ref and y' = H0 dq
    out5 = thesis_outputs(5)
    y_gen, dy_gen = lie[0], lie[1]
    np.testing.assert_allclose(y_gen, out5.y(q), atol=1e-12)
    np.testing.assert_allclose(dy_gen, out5.H0 @ dq, atol=1e-12, err_msg="generated y' vs H0 dq")
    A_hand = out5.H0 @ np.linalg.solve(num.D(q), np.asarray(num.B, float))
    np.testing.assert_allclose(lie[2], A_hand, atol=1e-10, err_msg="generated L_g L_f h vs H0 D^-1 B")


def test_latex_export_has_every_matrix():
    sym = bc.derive(3, convention="thesis")
    tex = sym.latex()
    assert set(tex) >= {"D", "C", "G", "B", "Di", "Ci", "Gi", "Bi", "Q", "Pi"}
    assert "J_{1}" in tex["D"]
    # hand-written matrices of the thesis: B (2.49), Q (2.73), Pi (2.74)
    assert tex["B"] == sp.latex(sp.Matrix([[0, 0], [1, 0], [0, 1]]))
    assert tex["Q"] == sp.latex(sp.Matrix([[0, 1, 0], [1, 0, 0], [0, 0, 1]]))
    assert tex["Pi"] == sp.latex(sp.zeros(3, 1))
    # (2.39): D(2,2) = m1 l1^2 / 4 + J1, printed by sympy, is in the LaTeX of D
    P = sym.params
    d22 = sp.latex(P["J1"] + P["l1"] ** 2 * P["m1"] / 4)
    assert d22 in tex["D"], f"{d22} not in {tex['D']}"
    # and the document has one display per matrix
    doc = sym.latex_document()
    for k, v in tex.items():
        assert f"\\[ {k} = {v} \\]" in doc, k


def test_rabbit_agrees_with_pinocchio(rng):
    """An independent rigid-body library: Pinocchio's crba and nonLinearEffects on
    RABBIT built as a tree of revolute joints give our D and h (relative coordinates)."""
    pin = pytest.importorskip("pinocchio")
    from biped_course.bench import rabbit_pinocchio
    num = bc.numeric_model(5, coords="relative")
    model = rabbit_pinocchio(num.params)
    data = model.createData()
    for _ in range(5):
        q, dq = rng.normal(size=5) * 2, rng.normal(size=5)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(M, num.D(q), atol=1e-12, err_msg="D vs Pinocchio's crba")
        np.testing.assert_allclose(pin.nonLinearEffects(model, data, q, dq), num.h(q, dq),
                                   atol=1e-11, err_msg="h vs Pinocchio's nonLinearEffects")
        tau = np.r_[0.0, rng.normal(size=4)]
        np.testing.assert_allclose(pin.aba(model, data, q, dq, tau),
                                   np.linalg.solve(num.D(q), tau - num.h(q, dq)), atol=1e-10)

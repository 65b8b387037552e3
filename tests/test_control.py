"""Lie derivatives, relative degree, linear replacement, LQR, the IO-linearizing loop."""
import json
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import biped_course as bc
from biped_course.control import lie, lqr
from biped_course.control.controller import Controller, SingularDecouplingError, linearity_check, pose_on_outputs
from biped_course.control.design import design
from biped_course.control.outputs import VirtualConstraints, bezier, bezier_outputs, thesis_outputs


# ---------------------------------------------------------------------------
# Lie derivatives on small systems, against hand derivations
# ---------------------------------------------------------------------------
def pendulum():
    th, w, g, l, m = sp.symbols("theta omega g l m", positive=True)
    x = sp.Matrix([th, w])
    f = sp.Matrix([w, -g / l * sp.sin(th)])
    gv = sp.Matrix([0, 1 / (m * l ** 2)])
    return x, f, gv, (th, w, g, l, m)


def test_pendulum_lie_derivatives():
    x, f, g, (th, w, gg, l, m) = pendulum()
    h = th
    assert lie.lie_derivative(h, f, x) == sp.Matrix([w])
    assert lie.LgLf(h, f, g, x, k=0) == sp.Matrix([[0]])
    assert lie.LgLf(h, f, g, x, k=1) == sp.Matrix([[1 / (m * l ** 2)]])
    assert sp.simplify(lie.lie_derivative_k(h, f, x, 2)[0] + gg / l * sp.sin(th)) == 0
    # L_f^3 h = d/dxi(-g/l sin th) f = -g/l cos th * w
    assert sp.simplify(lie.lie_derivative_k(h, f, x, 3)[0] + gg / l * sp.cos(th) * w) == 0
    rd = lie.relative_degree(h, f, g, x)
    assert rd.r == [2]
    # the energy-like output w has relative degree 1
    assert lie.relative_degree(w, f, g, x).r == [1]


def cart_pole():
    """Cart-pole (Tedrake, Underactuated Robotics, ch. 3), theta = 0 hanging down."""
    xc, th, dx, dth = sp.symbols("x theta dx dtheta")
    mc, mp, l, g = sp.symbols("m_c m_p l g", positive=True)
    den = mc + mp * sp.sin(th) ** 2
    f = sp.Matrix([dx, dth,
                   mp * sp.sin(th) * (l * dth ** 2 + g * sp.cos(th)) / den,
                   (-mp * l * dth ** 2 * sp.cos(th) * sp.sin(th) - (mc + mp) * g * sp.sin(th))
                   / (l * den)])
    gv = sp.Matrix([0, 0, 1 / den, -sp.cos(th) / (l * den)])
    return sp.Matrix([xc, th, dx, dth]), f, gv, (xc, th, dx, dth, mc, mp, l, g, den)


def test_cart_pole_lie_derivatives():
    x, f, g, (xc, th, dx, dth, mc, mp, l, gg, den) = cart_pole()
    h = sp.Matrix([xc, th])
    assert lie.lie_derivative(h, f, x) == sp.Matrix([dx, dth])
    rd = lie.relative_degree(h, f, g, x)
    assert rd.r == [2, 2]
    assert sp.simplify(rd.decoupling - sp.Matrix([[1 / den], [-sp.cos(th) / (l * den)]])) == sp.zeros(2, 1)
    assert sp.simplify(rd.Lf_r - f[2:, :]) == sp.zeros(2, 1)
    # the pole angle alone loses its input at theta = pi/2 (horizontal pole)
    single = lie.relative_degree(th, f, g, x)
    assert single.decoupling[0].subs(th, sp.pi / 2) == 0


def test_relative_degrees_of_known_systems():
    x1, x2, x3 = sp.symbols("x1:4")
    x = sp.Matrix([x1, x2, x3])
    f = sp.Matrix([x2, x3, 0])                         # a triple integrator
    g = sp.Matrix([0, 0, 1])
    assert lie.relative_degree(x1, f, g, x).r == [3]
    assert lie.relative_degree(x2, f, g, x).r == [2]
    assert lie.relative_degree(x3, f, g, x).r == [1]
    assert lie.relative_degree(x1 + x3, f, g, x).r == [1]
    # an output the input never reaches
    with pytest.raises(ValueError, match="relative degree is undefined"):
        lie.relative_degree(x1, sp.Matrix([0, 0, 0]), g, x)


@pytest.mark.parametrize("r", [[2, 2], [1, 3], [2, 2, 2, 2], [3]])
def test_linear_replacement_is_integrator_chains(r):
    Az, Bz, Cz, Dz = lqr.linear_replacement_numeric(r)
    n = sum(r)
    # transfer function C (sI - A)^-1 B = diag(1/s^r_i): check at s = 2
    s = 2.0
    G = Cz @ np.linalg.solve(s * np.eye(n) - Az, Bz) + Dz
    np.testing.assert_allclose(G, np.diag([s ** -ri for ri in r]), atol=1e-14)


def test_thesis_replacement_printed():                                          # (2.115)
    Az, Bz, Cz, Dz = lie.linear_replacement([2, 2])
    assert Az == sp.Matrix([[0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]])
    assert Bz == sp.Matrix([[0, 0], [1, 0], [0, 0], [0, 1]])
    assert Cz == sp.Matrix([[1, 0, 0, 0], [0, 0, 1, 0]])
    assert Dz == sp.zeros(2, 2)


def test_biped_relative_degree_and_decoupling_symbolic():
    sym = bc.derive(3, convention="thesis")
    xi, f, g, info = lie.biped_vector_fields(sym)
    out = thesis_outputs(3)
    rd = lie.relative_degree(out.symbolic(sym.q), f, g, xi)
    assert rd.r == [2, 2]
    b = info["b"]
    # L_g L_f h = dh/dq D^-1 B: rows of D^-1 B for q3 and q2
    assert rd.decoupling == sp.Matrix([b.row(2), b.row(1)])


# ---------------------------------------------------------------------------
# LQR
# ---------------------------------------------------------------------------
def test_printed_weights_give_200_20sqrt2_in_both_blocks():                     # errata 3
    res = lqr.design([2, 2], lqr.THESIS_ZMAX, lqr.THESIS_VMAX)
    block = [200, 20 * np.sqrt(2)]
    np.testing.assert_allclose(res.K, [[*block, 0, 0], [0, 0, *block]], atol=1e-9)
    assert not np.allclose(res.K, lqr.THESIS_K)
    # exactly where and by how much: the second block, [200, 20 sqrt 2] vs [40, 4 sqrt 30]
    expected_diff = np.array([[0, 0, 0, 0], [0, 0, 160, 20 * np.sqrt(2) - 4 * np.sqrt(30)]])
    np.testing.assert_allclose(res.K - lqr.THESIS_K, expected_diff, atol=1e-9,
                               err_msg="K from the printed weights minus the printed K")


def test_z3max_half_gives_printed_second_block():
    res = lqr.design([2, 2], [0.1, 1.0, 0.5, 1.0], lqr.THESIS_VMAX)
    np.testing.assert_allclose(res.K, lqr.THESIS_K, atol=1e-9)
    np.testing.assert_allclose(res.K[1, 2:], [40, 4 * np.sqrt(30)], atol=1e-9)


def test_poles_of_printed_K_differ_from_printed_poles():                       # errata 4
    c = lqr.thesis_comparison()
    np.testing.assert_allclose(np.sort(c["poles_of_printed_K"].real),
                               [-19.8997, -14.1421, -14.1421, -2.0102], atol=2e-3)
    assert not np.allclose(np.sort(c["poles_of_printed_K"].real), np.sort(lqr.THESIS_POLES),
                           atol=1.0)
    # the exact values: each block of K is s^2 + k2 s + k1; [200, 20 sqrt 2] gives the
    # double root -10 sqrt 2, [40, 4 sqrt 30] gives -2 sqrt 30 +- sqrt 80
    exact = np.sort([-10 * np.sqrt(2), -10 * np.sqrt(2), -2 * np.sqrt(30) - np.sqrt(80),
                     -2 * np.sqrt(30) + np.sqrt(80)])
    np.testing.assert_allclose(np.sort(c["poles_of_printed_K"].real), exact, atol=1e-6,
                               err_msg="poles of the printed K vs the closed form")
    np.testing.assert_allclose(c["poles_of_printed_K"].imag, 0, atol=1e-6)
    # ... and the printed ones, as printed (2.137)
    np.testing.assert_allclose(c["poles_printed"], [-59.9666, -59.1359, -10.1461, -2.0011])
    np.testing.assert_allclose(np.sort(c["poles_from_printed_weights"].real),
                               [-10 * np.sqrt(2)] * 4, atol=1e-5,
                               err_msg="poles from the printed weights vs -10 sqrt 2")


@pytest.mark.parametrize("zmax,vmax", [(lqr.THESIS_ZMAX, lqr.THESIS_VMAX),
                                       ([0.3, 2.0, 0.05, 0.7], [5.0, 50.0])])
def test_lqr_riccati_closed_form_hurwitz(zmax, vmax):
    res = lqr.design([2, 2], zmax, vmax)
    Az, Bz, _, _ = lqr.linear_replacement_numeric([2, 2])
    assert res.riccati_residual(Az, Bz) < 1e-9 * max(1.0, np.abs(res.P).max())
    for i in range(2):
        qp, qv = 1 / zmax[2 * i] ** 2, 1 / zmax[2 * i + 1] ** 2
        np.testing.assert_allclose(res.K[i, 2 * i:2 * i + 2],
                                   lqr.double_integrator_gain(qp, qv, 1 / vmax[i] ** 2),
                                   rtol=1e-9)
    assert np.all(res.poles.real < 0)


def test_lqr_with_cross_term_matches_python_control():
    control = pytest.importorskip("control")
    Az, Bz, _, _ = lqr.linear_replacement_numeric([2, 2])
    Q, R = lqr.weights([0.3, 2.0, 0.05, 0.7], [5.0, 50.0])
    N = np.array([[0.01, 0.0], [0.0, 0.0], [0.0, 0.002], [0.0, 0.0]])
    ours = lqr.lqr(Az, Bz, Q, R, N)
    K, S, E = control.lqr(Az, Bz, Q, R, N)
    np.testing.assert_allclose(ours.K, K, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(np.sort(ours.poles.real), np.sort(np.real(E)), rtol=1e-7)


def test_lqr_scalar_cross_term_closed_form():
    """x' = a x + b u with cost q x^2 + r u^2 + 2 n x u: the Riccati equation
    b^2 P^2 + 2 (b n - a r) P + (n^2 - q r) = 0 has the positive root below, and
    K = (b P + n) / r.  r != 1 so that R^-1 must multiply N' too."""
    a, b, q, r, n = 0.7, 2.0, 3.0, 0.25, 0.4
    P = ((a * r - b * n) + np.sqrt((a * r - b * n) ** 2 - b ** 2 * (n ** 2 - q * r))) / b ** 2
    K = (b * P + n) / r
    res = lqr.lqr([[a]], [[b]], [[q]], [[r]], [[n]])
    assert res.P[0, 0] == pytest.approx(P, rel=1e-10), f"Riccati P {res.P} vs closed form {P}"
    assert res.K[0, 0] == pytest.approx(K, rel=1e-10), f"gain K {res.K} vs closed form {K}"
    assert res.poles[0].real == pytest.approx(a - b * K, rel=1e-10), \
        f"pole {res.poles} vs a - b K = {a - b * K}"


def test_lqr_cross_term_gain_is_optimal_by_lyapunov():
    """With N != 0 and R != I, the cost of a gain K from x0 is x0' X x0 where X solves
    the Lyapunov equation of the closed loop (no Riccati involved).  For the LQR gain
    X equals the Riccati P, and any perturbation of K costs more."""
    from scipy.linalg import solve_continuous_are, solve_continuous_lyapunov
    Az, Bz, _, _ = lqr.linear_replacement_numeric([2, 2])
    Q, R = lqr.weights([0.3, 2.0, 0.05, 0.7], [5.0, 50.0])
    N = np.array([[0.01, 0.0], [0.0, 0.003], [0.0, 0.002], [0.004, 0.0]])
    res = lqr.lqr(Az, Bz, Q, R, N)
    P = solve_continuous_are(Az, Bz, Q, R, s=N)
    np.testing.assert_allclose(res.P, P, rtol=1e-10, err_msg="Riccati P vs scipy")
    np.testing.assert_allclose(res.K, np.linalg.inv(R) @ (Bz.T @ P + N.T), rtol=1e-10,
                               err_msg="K vs R^-1 (B'P + N') from scipy's P")

    def cost_matrix(K):
        Acl = Az - Bz @ K
        W = Q - N @ K - K.T @ N.T + K.T @ R @ K       # z'Qz + v'Rv + 2 z'Nv with v = -Kz
        return solve_continuous_lyapunov(Acl.T, -W)
    X = cost_matrix(res.K)
    np.testing.assert_allclose(X, res.P, rtol=1e-8, atol=1e-10,
                               err_msg="cost of the LQR gain (Lyapunov) vs Riccati P")
    rng = np.random.default_rng(7)
    for _ in range(5):
        dK = rng.normal(size=res.K.shape) * 1e-3 * (np.abs(res.K) + 1e-3)
        assert np.all(np.linalg.eigvals(Az - Bz @ (res.K + dK)).real < 0)
        extra = np.trace(cost_matrix(res.K + dK) - X)
        assert extra > 0, f"a perturbed gain costs less ({extra:.3g}): K is not optimal"


def test_double_integrator_cross_term_on_velocity_closed_form():
    """y'' = v with cost q1 y^2 + q2 y'^2 + r v^2 + 2 n y' v.  Since 2 n y' v =
    n d(y'^2)/dt, the cross term only adds the constant -n y'(0)^2 to the cost: the
    optimal gain is the plain closed form [sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))] and
    P is the plain one minus n on its (2, 2) entry."""
    q1, q2, r, n = 4.0, 1.5, 0.04, 0.05
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    k1 = np.sqrt(q1 / r)
    expected_K = np.array([k1, np.sqrt(q2 / r + 2 * k1)])
    p12 = np.sqrt(q1 * r)
    p22 = r * expected_K[1]
    expected_P = np.array([[p12 * expected_K[1], p12], [p12, p22]]) - np.diag([0.0, n])
    res = lqr.lqr(A, B, np.diag([q1, q2]), [[r]], [[0.0], [n]])
    np.testing.assert_allclose(res.K.ravel(), expected_K, rtol=1e-9,
                               err_msg="double-integrator gain with cross term vs closed form")
    np.testing.assert_allclose(res.P, expected_P, rtol=1e-9,
                               err_msg="double-integrator Riccati P with cross term vs closed form")


@pytest.mark.parametrize("bad", [[0.1, 0, 0.1, 1], [0.1, -1, 0.1, 1], [np.nan, 1, 0.1, 1]])
def test_weights_reject_bad_bounds(bad):
    with pytest.raises(ValueError, match="z_max"):
        lqr.weights(bad, [20, 20])


# ---------------------------------------------------------------------------
# outputs and the closed loop
# ---------------------------------------------------------------------------
def test_bezier_derivatives_by_finite_differences():
    alpha = np.array([[0.1, 0.5, -0.3, 0.2, 0.9], [1.0, 1.0, 1.0, 1.0, 1.0]])
    for s in (0.0, 0.3, 0.77, 1.0):
        b, d1, d2 = bezier(alpha, s)
        e = 1e-5
        bp, bm = bezier(alpha, s + e)[0], bezier(alpha, s - e)[0]
        np.testing.assert_allclose(d1, (bp - bm) / (2 * e), atol=1e-8)
        np.testing.assert_allclose(d2, (bp - 2 * b + bm) / e ** 2, atol=1e-4)
        np.testing.assert_allclose(b[1], 1.0)
    np.testing.assert_allclose(bezier(alpha, 0.0)[0], alpha[:, 0])
    np.testing.assert_allclose(bezier(alpha, 1.0)[0], alpha[:, -1])


def test_output_jacobian_and_curvature(rng):
    out = bezier_outputs(5)
    q, dq = np.array([0.05, 3.0, 3.1, 0.3, 0.1]), rng.normal(size=5)
    y, dy, H, curv = out.evaluate(q, dq)
    e = 1e-6
    Hfd = np.column_stack([(out.y(q + e * ei) - out.y(q - e * ei)) / (2 * e) for ei in np.eye(5)])
    np.testing.assert_allclose(H, Hfd, atol=1e-7)
    # curvature = d/dt(H) dq along q(t) = q + t dq
    dHdt = (out.H(q + e * dq) - out.H(q - e * dq)) / (2 * e)
    np.testing.assert_allclose(curv, dHdt @ dq, atol=1e-6)


@pytest.mark.parametrize("dof,conv,kind", [(3, "thesis", "thesis"), (3, "physical", "bezier"),
                                           (5, "physical", "bezier"), (5, "thesis", "thesis")])
def test_ydd_along_a_trajectory(dof, conv, kind):
    """Along a simulated closed loop, L_f^2 h + L_g L_f h u equals y'' by numerical
    differentiation of y(t)."""
    d = design(dof, conv, kind, symbolic_check=False)
    ctrl = d.controller()
    n = dof
    x0 = np.concatenate([d.reference_pose, np.zeros(n)])
    x0[:n] += 0.02                                   # start off the constraints
    f = ctrl.closed_loop()
    sol = solve_ivp(f, (0, 0.2), x0, method="DOP853", rtol=1e-12, atol=1e-12,
                    dense_output=True)
    assert sol.success
    h = 1e-4
    for t in (0.05, 0.1, 0.15):
        ys = [ctrl.outputs.y(sol.sol(t + k * h)[:n]) for k in (-1, 0, 1)]
        ydd_fd = (ys[0] - 2 * ys[1] + ys[2]) / h ** 2
        x = sol.sol(t)
        _, u, _, _ = ctrl.torques(x[:n], x[n:])
        y, dy, A, Lf2 = ctrl.lie(x[:n], x[n:])
        np.testing.assert_allclose(Lf2 + A @ u, ydd_fd, atol=2e-4 * max(1, np.abs(ydd_fd).max()))
        # and it is the LQR's v: y'' = -K z
        np.testing.assert_allclose(Lf2 + A @ u, -ctrl.K @ ctrl.z(y, dy), atol=1e-8)
        # the same from a route that uses neither Lf2 nor A: y'' of the simulated
        # trajectory (finite differences) against the LQR law on y, y' of the samples
        yd_fd = (ys[2] - ys[0]) / (2 * h)
        v = -ctrl.K @ ctrl.z(ys[1], yd_fd)
        np.testing.assert_allclose(ydd_fd, v, atol=2e-4 * max(1, np.abs(v).max()),
                                   err_msg=f"y'' (finite differences) vs -K z at t = {t}")


def test_linearity_check_matches_replacement():                                 # section 2.7
    th = bc.preset("thesis3")
    m = bc.derive(3, convention="thesis").numeric(th["params"])
    res = linearity_check(m, thesis_outputs(3), th["q0"], t_end=0.5)
    assert np.abs(res["y"][-1]).max() > 0.1                   # the step really moved y
    assert res["max_error"] < 1e-8
    np.testing.assert_allclose(res["gain"], 1.0, atol=1e-7)
    # a plant that differs from the linearized model needs "gain constants" (fig. 2.7)
    heavier = m.with_params(m3=0.4)
    res2 = linearity_check(m, thesis_outputs(3), th["q0"], t_end=0.5, plant=heavier)
    assert res2["max_error"] > 1e-3
    assert abs(res2["gain"][0] - 1) > 0.05


def test_saturation_limits_torques():
    d = design(3, "physical", "thesis", symbolic_check=False)
    ctrl = d.controller(u_max=0.5)
    q = d.reference_pose + np.array([0.0, 0.3, 0.2])
    M, u, _, _ = ctrl.torques(q, np.zeros(3))
    assert np.abs(M).max() > 0.5
    assert np.abs(u).max() <= 0.5
    np.testing.assert_allclose(u, np.clip(M, -0.5, 0.5))


def test_saturated_closed_loop_accelerations_by_hand():
    """The closed loop's accelerations equal D^-1 (B u - h) with the model's D, h, B
    (numpy here); unsaturated, they make y'' = H q'' + curvature equal to v = -K z;
    saturated, y'' misses v by exactly H D^-1 B (u_sat - M)."""
    d = design(3, "physical", "thesis", symbolic_check=False)
    m, out = d.model, d.outputs
    q = d.reference_pose + np.array([0.0, 0.3, 0.2])
    dq = np.array([0.4, -0.3, 0.2])
    x = np.r_[q, dq]
    D, hv, B = m.D(q), m.h(q, dq), np.asarray(m.B, float)
    y, dy, H, curv = out.evaluate(q, dq)
    v = -d.lqr.K @ np.column_stack([y, dy]).ravel()
    free = d.controller()
    M = free.torques(q, dq)[0]
    ddq_free = np.linalg.solve(D, B @ M - hv)
    np.testing.assert_allclose(free.closed_loop()(0.0, x)[3:], ddq_free, rtol=1e-10,
                               err_msg="unsaturated closed loop vs D^-1 (B M - h)")
    np.testing.assert_allclose(H @ ddq_free + curv, v, rtol=1e-9, atol=1e-9,
                               err_msg="unsaturated y'' vs v = -K z")
    sat = d.controller(u_max=0.5)
    Ms, us, _, _ = sat.torques(q, dq)
    np.testing.assert_allclose(Ms, M, rtol=1e-12, err_msg="saturation changed the demand M")
    assert np.abs(M).max() > 0.6, f"the test pose must saturate: M = {M}"
    u_sat = np.array([min(max(mi, -0.5), 0.5) for mi in M])
    ddq_sat = np.linalg.solve(D, B @ u_sat - hv)
    np.testing.assert_allclose(sat.closed_loop()(0.0, x)[3:], ddq_sat, rtol=1e-10,
                               err_msg="saturated closed loop vs D^-1 (B u_sat - h)")
    miss = H @ np.linalg.solve(D, B @ (u_sat - M))
    assert np.abs(miss).max() > 1e-2
    np.testing.assert_allclose(H @ ddq_sat + curv - v, miss, rtol=1e-9, atol=1e-9,
                               err_msg="saturated y'' - v vs H D^-1 B (u_sat - M)")


def test_singular_decoupling_is_reported():
    m = bc.derive(3).numeric()
    twice_torso = VirtualConstraints([[0, 0, 1], [0, 0, 1]], [0.1, 0.1])
    ctrl = Controller(m, twice_torso, np.zeros((2, 4)))
    q = np.array([2.9, 2.6, 0.5])
    with pytest.raises(SingularDecouplingError, match=r"singular at t = 0.1230 s.*q = \[2.9, 2.6, 0.5\]"):
        ctrl.torques(q, np.zeros(3), t=0.123)


def test_controller_rejects_mismatched_design():
    m = bc.derive(3).numeric()
    with pytest.raises(ValueError, match="outputs for 2 inputs"):
        Controller(m, thesis_outputs(5), np.zeros((4, 8)))
    with pytest.raises(ValueError, match="K has shape"):
        Controller(m, thesis_outputs(3), np.zeros((2, 3)))


def test_pose_on_outputs_zeroes_them():
    out = bezier_outputs(5)
    q = pose_on_outputs(out, bc.preset("rabbit")["q0"])
    assert np.abs(out.y(q)).max() < 1e-12


# ---------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------
def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "biped_course", *args], capture_output=True,
                          text=True)


@pytest.mark.parametrize("dof", [3, 5])
def test_cli_design_json(dof):
    out = run_cli("design", "--dof", str(dof), "--json")
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    m = 2 if dof == 3 else 4
    assert res["relative_degree"] == [2] * m
    assert np.array(res["K"]).shape == (m, 2 * m)
    assert len(res["poles"]) == 2 * m and all(p[0] < 0 for p in res["poles"])
    assert 1 <= res["decoupling_cond"] < 1e6
    # default bounds (2.133) for every output: each block is the double-integrator
    # closed form [sqrt(q/r), sqrt(q'/r + 2 sqrt(q/r))] = [200, 20 sqrt 2] ...
    np.testing.assert_allclose(res["K"], np.kron(np.eye(m), [200.0, 20 * np.sqrt(2)]),
                               atol=1e-9, err_msg="CLI K vs the closed form")
    # ... whose poles are the double root of s^2 + 20 sqrt 2 s + 200: -10 sqrt 2
    np.testing.assert_allclose(np.array(res["poles"])[:, 0], -10 * np.sqrt(2), atol=1e-4,
                               err_msg="CLI poles vs -10 sqrt 2")
    np.testing.assert_allclose(np.array(res["poles"])[:, 1], 0, atol=1e-4)
    # the decoupling matrix at the reference pose, by numpy: H0 D^-1 B (linear outputs)
    num = bc.numeric_model(dof)
    q_ref = np.array(res["reference_pose"])
    out = thesis_outputs(dof)
    assert np.abs(out.y(q_ref)).max() < 1e-12, "the reference pose must zero the outputs"
    cond = np.linalg.cond(out.H0 @ np.linalg.solve(num.D(q_ref), np.asarray(num.B, float)))
    assert res["decoupling_cond"] == pytest.approx(cond, rel=1e-10), \
        f"CLI decoupling_cond {res['decoupling_cond']} vs numpy {cond}"
    pinned = {3: 7.0631584, 5: 44.902091}[dof]
    assert res["decoupling_cond"] == pytest.approx(pinned, rel=1e-6), \
        f"decoupling_cond {res['decoupling_cond']} vs pinned {pinned}"
    assert res["riccati_residual"] < 1e-9


def test_cli_design_reproduces_printed_K_with_z3max_half():
    out = run_cli("design", "--dof", "3", "--convention", "thesis", "--zmax", "0.1", "1",
                  "0.5", "1", "--vmax", "20", "20", "--json")
    assert out.returncode == 0, out.stderr
    np.testing.assert_allclose(json.loads(out.stdout)["K"], lqr.THESIS_K, atol=1e-9)


@pytest.mark.parametrize("args,names", [
    (["--dof", "4"], ["--dof", "4"]), (["--zmax", "0.1", "1"], ["z_max", "2 entries"]),
    (["--vmax", "0", "1"], ["v_max", "positive"]), (["--outputs", "magic"], ["--outputs", "magic"]),
    (["--frobnicate"], ["--frobnicate"])])
def test_cli_design_bad_flags(args, names):
    out = run_cli("design", *args, "--json")
    assert out.returncode == 2
    err = json.loads(out.stdout)                  # under --json the error is JSON too
    assert set(err) == {"error", "status"} and err["status"] == 2
    assert all(word in err["error"] for word in names), err
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr
    msg = out.stderr.strip()
    assert "error:" in msg
    for word in names:
        assert word in msg, f"the error for {args} does not name {word!r}: {msg}"

"""Joint losses: the Rayleigh dissipation of the hips and knees (issue 15)."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import biped_course as bc
from biped_course import gait
from biped_course.errors import ModelError, SimulationError
from biped_course.model import kinematics
from biped_course.model.loader import numeric_model


def _state(dof, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(scale=0.5, size=dof), rng.normal(size=dof)


@pytest.mark.parametrize("dof", [3, 5])
def test_power_balance_energy_falls_at_minus_2R(dof):
    """u = 0: dE/dt = -dq' dR/ddq = -2R, E and the integral of 2R integrated together."""
    m = numeric_model(dof, losses=True).with_damping(np.arange(1.0, dof) * 0.4)
    q0, dq0 = _state(dof, 1)
    n = dof

    def f(t, x):
        q, dq = x[:n], x[n:2 * n]
        return np.r_[dq, m.accel(q, dq), 2 * m.R(q, dq)]
    sol = solve_ivp(f, (0, 0.6), np.r_[q0, dq0, 0.0], method="DOP853",
                    rtol=1e-12, atol=1e-12, dense_output=True)
    assert sol.success
    E0 = m.energy(q0, dq0)
    for t in np.linspace(0.1, 0.6, 6):
        x = sol.sol(t)
        dropped, dissipated = E0 - m.energy(x[:n], x[n:2 * n]), x[-1]
        assert dissipated > 1e-3                   # the damping did something
        assert abs(dropped - dissipated) < 1e-8, (t, dropped, dissipated)
    # and pointwise: the derivative of E along the flow is -2R (central differences)
    x, eps = np.r_[q0, dq0], 1e-6
    fx = f(0.0, np.r_[x, 0.0])[:2 * n]
    E = lambda z: m.energy(z[:n], z[n:])                                    # noqa: E731
    dE = (E(x + eps * fx) - E(x - eps * fx)) / (2 * eps)
    np.testing.assert_allclose(dE, -2 * m.R(q0, dq0), rtol=1e-6)
    np.testing.assert_allclose(dq0 @ m.damping_matrix @ dq0, 2 * m.R(q0, dq0), rtol=1e-12)


@pytest.mark.parametrize("dof", [3, 5])
def test_zero_damping_is_the_lossless_model_bit_for_bit(dof):
    a, b = numeric_model(dof), numeric_model(dof, losses=True)
    assert b.damping_names == [f"b{j}" for j in range(1, dof)]
    assert all(b.params[k] == 0.0 for k in b.damping_names)
    for seed in range(5):
        q, dq = _state(dof, seed)
        u = np.ones(dof - 1)
        assert np.array_equal(a.D(q), b.D(q))
        assert np.array_equal(a.h(q, dq), b.h(q, dq))
        assert np.array_equal(a.accel(q, dq, u), b.accel(q, dq, u))
        assert b.R(q, dq) == 0.0 and a.R(q, dq) == 0.0


@pytest.mark.parametrize("name", ["walk3", "rabbit5"])
def test_zero_damping_walk_bit_for_bit(name):
    ref = gait.walk(name, 3)
    for res in (gait.damping_walk(name, 0.0, 3),                    # the model with losses
                gait.damping_walk(name, 0.0, 3, mismatch=True)):    # a plant at b = 0
        assert res.outcome.ok
        assert np.array_equal(res.x_final, ref.x_final)
        assert np.array_equal(res.u, ref.u)


def test_changing_b_never_rederives_and_h_carries_the_term():
    m = numeric_model(3, losses=True)
    m2 = m.with_params(b1=0.5)
    assert m2.dyn is m.dyn                       # the same generated module
    q, dq = _state(3)
    np.testing.assert_allclose(m2.h(q, dq) - m.h(q, dq), [0.5 * dq[0], 0, 0], atol=1e-14)
    np.testing.assert_allclose(m2.damping_matrix, np.diag([0.5, 0, 0]))
    sym = bc.derive(3, losses=True)
    tex = sym.latex()
    assert {"R", "Bd", "S"} <= set(tex) and "b_{1}" in tex["Bd"]
    src = sym.part_sources()["dynamics"]
    assert "def R(dq, p)" in src and "def damping_matrix(p)" in src and "LOSSES = True" in src
    assert "losses" not in bc.derive(3).latex_document()          # the lossless model as it was


def test_negative_damping_is_rejected_by_name():
    m = numeric_model(5, losses=True)
    with pytest.raises(ModelError, match="b3=-0.1"):
        m.with_params(b3=-0.1)
    with pytest.raises(ModelError, match="b1"):
        m.with_damping(-1.0)
    with pytest.raises(ModelError, match="losses=True"):
        numeric_model(5).with_params(b1=0.5)


def test_io_linearization_still_gives_ydd_equal_v_with_losses():
    """y'' (finite differences along the closed loop) = v = -K z with b in the model."""
    w = gait.build("walk3", damping=[1.5, 0.8])
    ctrl = w.controller
    n = w.model.dof
    x0 = np.r_[w.gait["q0"], w.gait["dq0"]]
    x0[:n] += 0.02                                   # off the constraints
    sol = solve_ivp(ctrl.closed_loop(), (0, 0.2), x0, method="DOP853", rtol=1e-12,
                    atol=1e-12, dense_output=True)
    assert sol.success
    h = 1e-4
    for t in (0.05, 0.1, 0.15):
        ys = [ctrl.outputs.y(sol.sol(t + k * h)[:n]) for k in (-1, 0, 1)]
        ydd_fd = (ys[0] - 2 * ys[1] + ys[2]) / h ** 2
        yd_fd = (ys[2] - ys[0]) / (2 * h)
        v = -ctrl.K @ ctrl.z(ys[1], yd_fd)
        np.testing.assert_allclose(ydd_fd, v, atol=2e-4 * max(1, np.abs(v).max()))


# the motor joints by their angle definitions: link and hip-side neighbour, by name
JOINTS = {3: [("stance leg", "torso"), ("swing leg", "torso")],
          5: [("stance shin", "stance thigh"), ("stance thigh", "torso"),
              ("swing thigh", "torso"), ("swing shin", "swing thigh")]}


def _joint_angles(m, q):
    """Joint angles from the link directions of the positions: nothing of the model's
    psi or S is used."""
    P = m.positions(q)
    ch = kinematics.chain(m.dof, m.coords)
    d = {lk.name: P[lk.tip] - P[lk.base] for lk in ch.links}
    ang = {k: np.arctan2(v[1], v[0]) for k, v in d.items()}
    return np.array([np.angle(np.exp(1j * (ang[a] - ang[b]))) for a, b in JOINTS[m.dof]])


def _S_fd(m, q, eps=1e-6):
    return np.column_stack([(_joint_angles(m, q + eps * e) - _joint_angles(m, q - eps * e))
                            / (2 * eps) for e in np.eye(m.dof)])


@pytest.mark.parametrize("dof", [3, 5])
@pytest.mark.parametrize("coords", ["shape", "relative"])
def test_damping_acts_on_the_physical_joints(dof, coords):
    """Q = S' tau, tau_j = -b_j qd_j, with S from the joint angle definitions."""
    b = np.arange(1.0, dof) * 0.7                 # unequal: checks the numbering
    m = numeric_model(dof, coords=coords, losses=True).with_damping(b)
    assert m.joint_names == [f"{a} vs {c}" for a, c in JOINTS[dof]]
    lossless = numeric_model(dof, coords=coords)
    q, dq = _state(dof, 3)
    S = _S_fd(m, q)
    np.testing.assert_allclose(np.abs(S), np.abs(m.S), atol=1e-7)
    Q = S.T @ (-b * (S @ dq))                      # virtual work of the joint torques
    np.testing.assert_allclose(-(m.h(q, dq) - lossless.h(q, dq)), Q, atol=1e-8)
    np.testing.assert_allclose(m.R(q, dq), 0.5 * np.sum(b * (S @ dq) ** 2), rtol=1e-8)


@pytest.mark.parametrize("dof", [3, 5])
def test_equal_power_in_shape_and_relative_coordinates(dof):
    b = np.arange(1.0, dof) * 0.3 + 0.1
    ms = numeric_model(dof, losses=True).with_damping(b)
    mr = numeric_model(dof, coords="relative", losses=True).with_damping(b)
    R, _ = kinematics.conversion(dof, "shape", "relative")
    R = np.array(R, float)
    for seed in range(3):
        q, dq = _state(dof, seed)
        qr, dqr = bc.shape2rel(q), R @ dq
        np.testing.assert_allclose(mr.positions(qr), ms.positions(q), atol=1e-12)
        np.testing.assert_allclose(mr.R(qr, dqr), ms.R(q, dq), rtol=1e-12)
        Ps = dq @ (ms.h(q, dq) - numeric_model(dof).h(q, dq))
        Pr = dqr @ (mr.h(qr, dqr) - numeric_model(dof, coords="relative").h(qr, dqr))
        np.testing.assert_allclose(Pr, Ps, rtol=1e-9)
        np.testing.assert_allclose(mr.joint_rates(dqr), ms.joint_rates(dq), atol=1e-12)


def test_known_damping_leaves_the_gait_unchanged_mismatch_does_not():
    """The damping lies in the range of B: a controller that knows it cancels it (the
    same gait, more torque); one that does not leaves a tracking error."""
    ref = gait.walk("walk3", 3)
    known = gait.damping_walk("walk3", 2.0, 3)
    np.testing.assert_allclose(known.x_final, ref.x_final, atol=1e-8)
    assert gait.cost_of_transport(known) > gait.cost_of_transport(ref)
    assert gait.peak_torque(known) >= gait.peak_torque(ref) - 1e-9
    mis = gait.damping_walk("walk3", 2.0, 3, mismatch=True)
    assert np.abs(mis.x_final - ref.x_final).max() > 1e-4
    with pytest.raises(SimulationError, match="only in its joint damping"):
        w = gait.build("walk3")
        w.with_(plant=numeric_model(3, dict(w.model.params, m3=20.0), losses=True))


def test_cost_of_transport_by_hand():
    res = gait.walk("walk3", 2)
    m = res.walker.model
    P = res.u * (res.dq @ m.B)
    work = np.trapezoid(np.clip(P, 0, None).sum(axis=1), res.t)
    d = res.stance_x_final - res.stance_x[0]
    assert gait.cost_of_transport(res) == pytest.approx(work / (m.total_mass * m.params["g"] * d),
                                                        rel=1e-9)


def test_damping_searches_side_by_side_equal_the_serial_ones():
    """gait.damping_limits runs its bisections on a process pool; each is
    gait.largest_damping run in this process, bracket and walks alike.  The
    capped search (known damping) returns at once, the mismatched one bisects."""
    kw = dict(steps=6, b_max=20.0, tol=5.0, progress=False)
    par = gait.damping_limits(("walk3",), executor=2, **kw)["walk3"]
    known = gait.largest_damping("walk3", **kw)
    unknown = gait.largest_damping("walk3", mismatch=True, **kw)
    assert par["known"] == known and par["unknown"] == unknown
    assert known[1]["capped"] and known[0] == 20.0 and len(known[1]["walks"]) == 1
    b, info = unknown
    assert not info["capped"] and info["bracket"][1] - info["bracket"][0] <= 5.0
    assert info["walks"][0][0] == 20.0 and info["walks"][1][0] == 0.0   # the ends first
    assert 0.0 < b < 20.0


def test_damping_sweep_on_a_pool_equals_the_serial_sweep():
    bs = [0.0, 2.0, 4.0]
    a = gait.damping_sweep("walk3", bs, steps=3, executor="serial")
    b = gait.damping_sweep("walk3", bs, steps=3, executor=2)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert a["walked"].all() and np.all(np.diff(a["cot"]) > 0)       # losses cost energy


def test_peak_torque_is_the_largest_magnitude():
    """thesis3's largest torque is negative (its hip pulls back, about -5 N m against
    +0.3 N m at most): the peak is max |u| recomputed from the samples, not max u."""
    res = gait.walk("thesis3", 2)
    assert -res.u.min() > 2 * abs(res.u.max())
    assert gait.peak_torque(res) == pytest.approx(np.abs(res.u).max(), rel=1e-15)
    assert gait.peak_torque(res) == pytest.approx(-res.u.min(), rel=1e-15)

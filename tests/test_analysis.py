"""Is the gait physically possible (chapter 10): the stance-foot force two ways, the
static case, the impulses, lift-off and clearance recomputed independently, and the
feasibility report naming the conditions a walk violates."""
import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from biped_course import gait  # noqa: E402
from biped_course.course import plots  # noqa: E402
from biped_course.errors import ModelError, SimulationError  # noqa: E402
from biped_course.model import forces  # noqa: E402
from biped_course.sim import analysis  # noqa: E402

GAITS = ["walk3", "rabbit5"]


@pytest.fixture(scope="module")
def walks():
    """Three steps of walk3 and rabbit5 (RK4, Ts = 1 ms) and their forces."""
    out = {}
    for name in GAITS:
        w = gait.build(name)
        r = w.walk(3, w.gait["q0"], w.gait["dq0"], progress=False)
        out[name] = (w, r, analysis.walk_forces(r))
    return out


@pytest.mark.parametrize("name", GAITS)
def test_the_two_force_formulas_agree(name, walks):
    """The extended model's last two rows (the pin's multiplier) and the momentum
    balance F = dP/dt + [0, m g], at the walk's states and at random ones."""
    w, r, f = walks[name]
    m = w.model
    W = m.total_mass * m.params["g"]
    rng = np.random.default_rng(7)
    ks = np.r_[rng.integers(0, len(r.t), 30), [0, len(r.t) - 1]]
    for k in ks:
        ddq = m.accel(r.q[k], r.dq[k], r.u[k])
        F1 = forces.ground_reaction(m, r.q[k], r.dq[k], ddq)
        F2 = forces.ground_reaction_momentum(m, r.q[k], r.dq[k], ddq)
        assert np.abs(F1 - F2).max() < 1e-8 * W
        assert np.abs(f["F"][k] - F1).max() < 1e-8 * W        # walk_forces, every=1
    n = m.dof
    q, dq, ddq = rng.uniform(-3, 3, (3, 5, n))
    F1 = np.array([forces.ground_reaction(m, *s) for s in zip(q, dq, ddq)])
    assert np.abs(F1 - forces.ground_reaction_momentum(m, q, dq, ddq)).max() < 1e-8 * W
    # the batch accelerations are NumericModel.accel row by row
    u = rng.normal(size=(5, m.n_inputs)) * 20
    ref = np.array([m.accel(a, b, c) for a, b, c in zip(q, dq, u)])
    assert np.abs(forces.accelerations(m, q, dq, u) - ref).max() < 1e-9


@pytest.mark.parametrize("name", GAITS)
def test_standing_still_the_ground_carries_the_weight(name, walks):
    w, r, _ = walks[name]
    m = w.model
    q = np.array(r.q[0], float)
    # lean the torso (the last, absolute coordinate) until the centre of gravity is
    # above the stance foot: only then can the motors hold the pose
    from scipy.optimize import brentq

    def cog_x(a):
        qq = q.copy()
        qq[-1] = a
        return m.cog(qq)[0]
    a = brentq(cog_x, q[-1] - 1.5, q[-1] + 1.5, xtol=1e-14)
    q[-1] = a
    u = forces.static_torques(m, q)
    zero = np.zeros(m.dof)
    ddq = m.accel(q, zero, u)
    assert np.abs(ddq).max() < 1e-8
    W = m.total_mass * m.params["g"]
    for F in (forces.ground_reaction(m, q, zero, ddq),
              forces.ground_reaction_momentum(m, q, zero, ddq)):
        assert F == pytest.approx([0.0, W], abs=1e-7)
    with pytest.raises(ModelError, match="centre of gravity"):
        forces.static_torques(m, r.q[0])           # leaning: no torques hold it


@pytest.mark.parametrize("name", GAITS)
def test_impulse_and_liftoff_recomputed(name, walks):
    """The impulse a step records is the solution of (2.66) from the pre-impact state
    and the jump of the robot's linear momentum; the lift-off is the new swing foot's
    vertical velocity, from the relabelled post-impact state and kinematics alone."""
    w, r, f = walks[name]
    m = w.model
    n = m.dof
    x = np.r_[r.q[0], r.dq[0]]
    for s in r.steps:
        ph, _, _ = w.phase(x, 1e-3, 2.0, "rk4")
        assert ph.status == "impact"
        q, dq = ph.x_event[:n], ph.x_event[n:]
        DI, J = m.Di(q), m.J_end(q)
        A = np.block([[DI, -J.T], [J, np.zeros((2, 2))]])
        sol = np.linalg.solve(A, np.r_[DI @ np.r_[dq, 0, 0], 0, 0])
        assert s.F == pytest.approx(sol[n + 2:], abs=1e-9)
        jump = forces.linear_momentum(m, q, sol[:n], sol[n:n + 2]) - forces.linear_momentum(m, q, dq)
        assert jump == pytest.approx(s.F, abs=1e-9)
        assert s.friction_ratio == pytest.approx(abs(s.F[0] / s.F[1]), rel=1e-12)
        # the next step starts from the relabelled state: its swing foot is the old
        # stance foot, on the ground, moving at the lift-off velocity
        k = np.flatnonzero(r.step == s.index + 1)
        qp, dqp = (r.q[k[0]], r.dq[k[0]]) if len(k) else (r.x_final[:n], r.x_final[n:])
        h = 1e-6
        v = (m.swing_foot(qp + h * dqp) - m.swing_foot(qp - h * dqp)) / (2 * h)
        assert m.swing_foot(qp)[1] == pytest.approx(0.0, abs=1e-9)
        assert v[1] == pytest.approx(s.liftoff, abs=1e-7)
        x = np.r_[qp, dqp]
    assert f["liftoff"] == pytest.approx([s.liftoff for s in r.steps])
    assert f["impulses"] == pytest.approx(np.array([s.F for s in r.steps]))


@pytest.mark.parametrize("name", GAITS)
def test_clearance_from_kinematics(name, walks):
    w, r, f = walks[name]
    m = w.model
    for j, s in enumerate(r.steps):
        sel = np.flatnonzero(r.step == s.index)
        tt = r.t[sel] - s.t0
        inner = sel[(tt >= 0.25 * s.duration) & (tt <= 0.75 * s.duration)]
        heights = [m.swing_foot(r.q[k])[1] for k in inner]
        assert f["clearance"][j] == pytest.approx(min(heights), abs=1e-12)
        assert f["clearance_t"][j] == r.t[inner[int(np.argmin(heights))]]
    k = len(r.t) // 3
    assert f["foot_height"][k] == pytest.approx(m.swing_foot(r.q[k])[1], abs=1e-12)
    assert (f["clearance_min"] > 0.01) == (name == "rabbit5")      # knees lift the foot


def test_report_passes_walk3_with_generous_limits(walks):
    _, r, f = walks["walk3"]
    rep = analysis.feasibility(r, mu=1.0, u_max=1000.0, clearance=-0.01)
    assert rep.ok and rep.violations == []
    assert all(v > 0 for v in rep.margins.values())
    assert rep.margins["friction"] == pytest.approx(1.0 - f["friction_ratio_max"])
    assert rep.margins["torque"] == pytest.approx(1000.0 - f["peak_torque"])
    assert "physically possible" in rep.summary()
    assert rep.row()["verdict"] == "possible"


@pytest.mark.parametrize("name", GAITS)
def test_report_names_each_violated_condition(name, walks):
    _, r, f = walks[name]
    mu = 0.9 * f["friction_ratio_max"]            # below what the stance foot needs
    u_lim = 0.9 * f["peak_torque"]
    rep = analysis.feasibility(r, mu=mu, u_max=u_lim, clearance=-1.0)
    names = {v.condition for v in rep.violations}
    assert {"friction", "torque", "impact friction"} <= names
    assert not {"normal force", "impact normal", "lift-off", "clearance"} & names
    v = rep.violated("friction")
    assert v.value == pytest.approx(f["friction_ratio_max"]) and v.limit == mu
    k = int(np.argmax(f["friction_ratio"]))
    assert v.t == f["t"][k] and v.step == f["step"][k] and v.count >= 1
    tv = rep.violated("torque")
    assert tv.value == pytest.approx(f["peak_torque"]) and tv.per == "samples"
    assert r.step[np.flatnonzero(r.t == tv.t)[0]] == tv.step
    text = rep.summary()
    assert "VIOLATED friction (2.64)" in text and "VIOLATED torque" in text
    assert "step" in str(v) and "t =" in str(v)
    assert rep.margins["friction"] < 0 and rep.margins["torque"] < 0
    # per-joint limits: a generous one on the joint that peaks passes it
    j = int(np.argmax(np.abs(r.u).max(axis=0)))
    lims = np.full(r.u.shape[1], 1e4)
    lims[j] = 0.5 * f["peak_torque"]
    assert analysis.feasibility(r, u_max=lims).violated("torque").detail.startswith(f"u{j + 1}")


def test_report_flags_clearance_lift_off_and_normal_force(walks):
    _, r, f = walks["walk3"]
    rep = analysis.feasibility(r, mu=1.0, clearance=0.02, liftoff_min=1.0,
                               normal_min=f["weight"])
    names = [v.condition for v in rep.violations]
    assert names == ["normal force", "lift-off", "clearance"]
    assert rep.violated("clearance").count == r.n_steps     # the straight leg scuffs
    assert rep.violated("lift-off").value == pytest.approx(f["liftoff_min"])
    assert np.isnan(rep.margins["torque"])                  # no motor limit given


def test_bad_limits_are_refused(walks):
    _, r, _ = walks["walk3"]
    for kw, match in (({"mu": 0}, "mu"), ({"mu": "slippery"}, "mu"),
                      ({"u_max": -5}, "u_max"), ({"u_max": [1, 2, 3]}, "u_max"),
                      ({"clearance": "high"}, "clearance"), ({"every": 0}, "every"),
                      ({"mid": (0.8, 0.2)}, "mid")):
        with pytest.raises(SimulationError, match=match):
            analysis.feasibility(r, **kw)
    with pytest.raises(SimulationError):
        analysis.feasibility_table([])
    with pytest.raises(ModelError, match="q"):
        forces.ground_reaction(r.walker.model, [0, 1], [0, 0], [0, 0])


def test_table_and_plots(walks):
    reps = [analysis.feasibility(walks[n][1], mu=0.6, u_max=150.0, clearance=0.005)
            for n in GAITS]
    table = analysis.feasibility_table(reps)
    assert table.count("\n") == 3 and "fails: clearance" in table and "| rabbit5 |" in table
    fig = plots.ground_reaction(reps[1])
    assert len(fig.axes) == 2 and fig.axes[1].get_ylabel()
    assert "rabbit5" in fig.axes[0].get_title()
    ax = plots.clearance(reps[0])
    assert "mm" in ax.get_ylabel() and ax.get_legend() is not None
    ax = plots.clearance(walks["rabbit5"][2])            # a walk_forces dict works too
    fig = plots.feasibility_overview(reps)
    assert len(fig.axes) == 3
    with pytest.raises(SimulationError):
        plots.ground_reaction({"no": "forces"})
    import matplotlib.pyplot as plt
    plt.close("all")


def test_forces_of_a_damped_plant_use_the_plant():
    """With a controller on the lossless model and a damped plant, the ground reaction
    comes from the accelerations of the robot that was integrated."""
    w = gait.build("walk3", plant_damping=3.0)
    r = w.walk(1, w.gait["q0"], w.gait["dq0"], progress=False)
    f = analysis.walk_forces(r, every=25)
    k = f["t"].searchsorted(r.t[250])
    q, dq, u = r.q[250], r.dq[250], r.u[250]
    plant, model = w.plant, w.model
    F = forces.ground_reaction(plant, q, dq, plant.accel(q, dq, u))
    assert f["F"][k] == pytest.approx(F, abs=1e-6)
    assert np.abs(F - forces.ground_reaction(model, q, dq, model.accel(q, dq, u))).max() > 1e-3


@pytest.mark.parametrize("name", GAITS)
def test_ground_reaction_is_newtons_law_on_the_centre_of_mass(name, walks):
    """F = m_total c'' + [0, m_total g], with c'' the second difference of the centre of
    mass along the walk's own samples (1 ms; samples next to an impact left out): an
    independent check of the forces the walk reports, and of the friction ratio,
    recomputed as |F_x / F_y| from those forces.  F_x takes both signs in these walks,
    so a lost absolute value cannot hide."""
    w, r, f = walks[name]
    m = w.model
    Mt, W = m.total_mass, m.total_mass * m.params["g"]
    dt = r.t[1] - r.t[0]
    c = np.array([m.cog(q) for q in r.q])
    k = 1 + np.flatnonzero((r.step[:-2] == r.step[1:-1]) & (r.step[1:-1] == r.step[2:]))
    newton = Mt * (c[k + 1] - 2 * c[k] + c[k - 1]) / dt ** 2 + np.array([0.0, W])
    assert np.abs(newton - f["F"][k]).max() < 1e-4 * W
    Fx, Fy = f["F"][:, 0], f["F"][:, 1]
    assert Fx.min() < -0.01 * W and Fx.max() > 0.01 * W and Fy.min() > 0
    np.testing.assert_allclose(f["friction_ratio"], np.abs(Fx) / Fy, rtol=1e-12)
    assert f["friction_ratio_max"] == pytest.approx(np.max(np.abs(Fx) / Fy), rel=1e-12)
    imp = np.array([s.F for s in r.steps])
    assert f["mu_needed"] == pytest.approx(
        max(np.max(np.abs(Fx) / Fy), np.max(np.abs(imp[:, 0]) / imp[:, 1])), rel=1e-12)


def test_spike_ratio_recomputed_off_the_limit_cycle():
    """The torque spike after each impact, recomputed from the demanded torques: for
    every completed step but the first, max |M| within 20 ms of the step's start over
    max |M| in the rest of the step.  The walk starts off its constraint surface (the
    second coordinate 0.1 rad off the HZD gait's start), where the first step's start
    spikes as the outputs are driven back to zero; that step must not be counted."""
    w = gait.build("rabbit5_hzd")
    q0 = np.array(w.gait["q0"], float)
    q0[1] += 0.1
    r = w.walk(4, q0, w.gait["dq0"], progress=False)
    f = analysis.walk_forces(r)
    done = [s for s in r.steps if s.status == "impact"]
    assert len(done) == 4
    ref = []
    for s in done:
        sel = np.flatnonzero(r.step == s.index)
        U = np.abs(r.M[sel]).max(axis=1)
        early = r.t[sel] - s.t0 <= 0.02
        ref.append(U[early].max() / U[~early].max())
    assert ref[0] > 1.5 > max(ref[1:])          # off the cycle the first step spikes
    assert len(f["spike_ratio"]) == len(done) - 1
    np.testing.assert_allclose(f["spike_ratio"], ref[1:], rtol=1e-12)

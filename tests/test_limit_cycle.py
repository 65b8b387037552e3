"""The preset gaits' limit cycles, pinned against an independent high-accuracy integration.

The walker's own path is the compiled RK4 kernel (fixed step, its own guard, dead zone
and fall rules).  The independent path below uses none of it: the pure-Python closed
loop of control.Controller, integrated by scipy's DOP853 at rtol 1e-10, with a guard
written here (the swing foot's height from model.positions, crossing downward,
accepted only ahead of the dead zone) and the model's impact map as the reset.

Both paths must find the same period-one fixed point, and both must reproduce the
reference numbers measured once with the DOP853 path:

    walk3    T = 1.04364304 s, speed 0.56632154 m/s, spectral radius 0.70703811
    rabbit5  T = 0.50081460 s, speed 0.79070307 m/s, spectral radius 0.75837433

(docs/gaits.md rounds them to 1.0436 s, 0.566 m/s, 0.707 and 0.5008 s, 0.791 m/s, 0.758).
RK4 at 1 ms and DOP853 agree on these to about 1e-8, so the tolerances below (1e-6 s,
1e-6 m/s, 1e-5) leave a wide margin for round-off and still catch an integrator, guard,
dead-zone, impact or Jacobian bug.
"""
from functools import cached_property

import numpy as np
import pytest

from biped_course import gait
from biped_course.sim import poincare
from biped_course.sim.hybrid import HybridSystem

REFERENCE = {
    "walk3": {"period": 1.04364304, "speed": 0.56632154, "spectral_radius": 0.70703811},
    "rabbit5": {"period": 0.50081460, "speed": 0.79070307, "spectral_radius": 0.75837433},
}
PERIOD_TOL, SPEED_TOL, RADIUS_TOL = 1e-6, 1e-6, 1e-5
WARMUP_STEPS = 40


def independent_hybrid_system(w):
    """The walker's closed loop as a HybridSystem built from the pure-Python controller,
    a guard and dead zone written here, and the model's impact map; DOP853 at 1e-10."""
    n = w.model.dof
    sw = w.model.swing_foot_index
    flow = w.controller.closed_loop()

    def swing_foot_height(t, x):
        return w.model.positions(x[:n])[sw, 1]

    def ahead_of_dead_zone(t, x):
        return w.model.positions(x[:n])[sw, 0] > w.x_dead

    def impact_and_swap(x):
        r = w.model.impact(x[:n], x[n:])
        return np.concatenate([r.q, r.dq])

    hs = HybridSystem(flow, swing_foot_height, impact_and_swap, accept=ahead_of_dead_zone,
                      t_max=2.0, method="DOP853", rtol=1e-10, atol=1e-12, name=w.name)
    hs.step_length = lambda xe: float(w.model.positions(xe[:n])[sw, 0])
    return hs


class Cycle:
    """Everything one gait's tests compare, computed once per module on first use (so
    a broken kernel fails the kernel's tests, not the independent path's)."""

    def __init__(self, name):
        self.name = name
        self.w = gait.build(name)

    @cached_property
    def walk(self):
        w = self.w
        r = w.walk(WARMUP_STEPS, w.gait["q0"], w.gait["dq0"], progress=False)
        assert r.n_steps == WARMUP_STEPS and not r.fell, (
            f"{self.name}: the RK4 kernel walk stopped after {r.n_steps} of "
            f"{WARMUP_STEPS} steps: {r.stop_reason}")
        return r

    @cached_property
    def kernel_fp(self):
        return poincare.fixed_point(self.w.hybrid_system(), self.walk.x_final)

    @cached_property
    def ivp_fp(self):
        # the independent path starts from a few of its own iterates of the gait's
        # initial state, not from the kernel's answer
        w = self.w
        hs = independent_hybrid_system(w)
        x0 = np.r_[w.gait["q0"], w.gait["dq0"]]
        start = poincare.iterate(hs, x0, 5)
        assert len(start) == 6, f"{self.name}: the DOP853 closed loop did not take 5 steps"
        return poincare.fixed_point(hs, start[-1], tol=1e-9)


@pytest.fixture(scope="module", params=["walk3", "rabbit5"])
def cycle(request):
    return Cycle(request.param)


def test_independent_dop853_limit_cycle_matches_reference(cycle):
    """The DOP853 path (pure-Python controller, own guard) reproduces the pinned period,
    speed and spectral radius."""
    ref, fp = REFERENCE[cycle.name], cycle.ivp_fp
    assert abs(fp.period - ref["period"]) < PERIOD_TOL, \
        f"{cycle.name}: DOP853 period {fp.period:.9f} s vs reference {ref['period']} s"
    assert abs(fp.speed - ref["speed"]) < SPEED_TOL, \
        f"{cycle.name}: DOP853 speed {fp.speed:.9f} m/s vs reference {ref['speed']} m/s"
    assert abs(fp.spectral_radius - ref["spectral_radius"]) < RADIUS_TOL, \
        f"{cycle.name}: DOP853 spectral radius {fp.spectral_radius:.9f} vs reference " \
        f"{ref['spectral_radius']}"
    assert fp.stable, f"{cycle.name}: DOP853 eigenvalues {fp.eigenvalues}"


def test_rk4_kernel_limit_cycle_matches_reference(cycle):
    """The compiled RK4 kernel's fixed point has the pinned period, speed and spectral
    radius."""
    ref, fp = REFERENCE[cycle.name], cycle.kernel_fp
    assert abs(fp.period - ref["period"]) < PERIOD_TOL, \
        f"{cycle.name}: RK4 kernel period {fp.period:.9f} s vs reference {ref['period']} s"
    assert abs(fp.speed - ref["speed"]) < SPEED_TOL, \
        f"{cycle.name}: RK4 kernel speed {fp.speed:.9f} m/s vs reference {ref['speed']} m/s"
    assert abs(fp.spectral_radius - ref["spectral_radius"]) < RADIUS_TOL, \
        f"{cycle.name}: RK4 kernel spectral radius {fp.spectral_radius:.9f} vs reference " \
        f"{ref['spectral_radius']}"


def test_rk4_kernel_and_dop853_find_the_same_fixed_point(cycle):
    """State, period, speed and every section eigenvalue's modulus agree between the
    compiled RK4 kernel and the independent DOP853 integration."""
    a, b = cycle.kernel_fp, cycle.ivp_fp
    dx = float(np.abs(a.x - b.x).max())
    assert dx < 1e-6, f"{cycle.name}: fixed points differ by {dx:.3g}: RK4 {a.x} vs DOP853 {b.x}"
    assert abs(a.period - b.period) < 1e-7, \
        f"{cycle.name}: period RK4 {a.period:.10f} s vs DOP853 {b.period:.10f} s"
    assert abs(a.speed - b.speed) < 1e-7, \
        f"{cycle.name}: speed RK4 {a.speed:.10f} vs DOP853 {b.speed:.10f} m/s"
    ea, eb = np.sort(np.abs(a.eigenvalues)), np.sort(np.abs(b.eigenvalues))
    assert ea.shape == eb.shape, f"{cycle.name}: section eigenvalues RK4 {ea} vs DOP853 {eb}"
    np.testing.assert_allclose(ea, eb, atol=1e-5,
                               err_msg=f"{cycle.name}: |eigenvalues| RK4 vs DOP853")


def test_walk_converges_to_the_independent_period(cycle):
    """The RK4 walk's last step time approaches the DOP853 period geometrically (the
    transient decays like the spectral radius to the power of the step count)."""
    r, ref = cycle.walk, cycle.ivp_fp
    err = abs(r.period - ref.period)
    bound = 10 * ref.spectral_radius ** (WARMUP_STEPS - 1)
    assert err < max(bound, 1e-7), \
        f"{cycle.name}: last step time {r.period:.9f} s vs DOP853 period {ref.period:.9f} s"


def test_walk_speed_is_total_distance_over_total_time(cycle):
    """WalkResult.speed over a walk started on the limit cycle equals the fixed point's
    speed, and equals the stance foot's world position divided by the elapsed time
    (read from the sampled points and times, not from the step list)."""
    w = cycle.w
    fp = cycle.ivp_fp
    n = w.model.dof
    r = w.walk(8, fp.x[:n], fp.x[n:], progress=False)
    assert r.n_steps == 8, r.stop_reason
    assert abs(r.speed - fp.speed) < 1e-6, \
        f"{cycle.name}: WalkResult.speed {r.speed:.9f} vs fixed-point speed {fp.speed:.9f}"
    assert r.speed == pytest.approx(r.stance_x_final / r.t_final, rel=1e-12), \
        f"speed {r.speed} vs distance {r.stance_x_final} / time {r.t_final}"
    # the stance foot at the first sample of the last step: 7 steps walked by then
    first = np.flatnonzero(r.step == r.step.max())[0]
    dist, t = r.points[first, 0, 0], r.t[first]
    assert abs(dist / t - fp.speed) < 1e-6, \
        f"{cycle.name}: distance {dist:.6f} m over {t:.6f} s = {dist / t:.9f} m/s vs " \
        f"fixed-point speed {fp.speed:.9f} m/s"
    # and over a transient (steps of different lengths) speed is still sum / sum
    tr = cycle.walk
    lengths = np.diff(np.r_[0.0, [tr.points[np.flatnonzero(tr.step == k)[0], 0, 0]
                                  for k in range(1, WARMUP_STEPS)], tr.stance_x_final])
    assert np.ptp(lengths) > 1e-6, "the warm-up walk should have unequal steps"
    expected = lengths.sum() / tr.t_final
    assert abs(tr.speed - expected) < 1e-9, \
        f"{cycle.name}: speed {tr.speed:.9f} vs total distance / total time {expected:.9f}"

"""Sweeps on any executor (serial, local processes, a Dask cluster) give the serial
result."""
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from biped_course import errors, gait
from biped_course.sim import poincare
from biped_course.sim.sweep import resolve_executor, sweep


@pytest.fixture(scope="module")
def walk3_cycle():
    w = gait.build("walk3")
    r = w.walk(20, w.gait["q0"], w.gait["dq0"])
    fp = poincare.fixed_point(w.hybrid_system(), r.x_final)
    n = w.model.dof
    d1 = np.zeros(2 * n)
    d1[n + 2] = 1.0                       # the torso's rate
    d2 = np.zeros(2 * n)
    d2[n] = 1.0                           # the stance leg's rate
    return fp.x, (d1, d2)


def basin_args(walk3_cycle):
    x_star, dirs = walk3_cycle
    return (gait.system_factory("walk3"), x_star, dirs, ([-0.5, 0.0, 2.0], [-3.0, 0.0, 0.4]))


def test_basin_is_the_same_serial_and_on_local_processes(walk3_cycle):
    args = basin_args(walk3_cycle)
    serial = poincare.basin(*args, steps=6, tol=5e-2, executor="serial")
    local = poincare.basin(*args, steps=6, tol=5e-2)                 # the default
    assert serial.shape == (3, 3) and serial[1, 1]                 # x* itself comes back
    assert not serial.all()                                        # a big push does not
    np.testing.assert_array_equal(local, serial)
    threads = poincare.basin(*args, steps=6, tol=5e-2, executor=ThreadPoolExecutor(2))
    np.testing.assert_array_equal(threads, serial)


def test_basin_on_a_dask_cluster_equals_serial(walk3_cycle):
    distributed = pytest.importorskip("distributed")
    args = basin_args(walk3_cycle)
    serial = poincare.basin(*args, steps=6, tol=5e-2, executor="serial")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        on_dask = poincare.basin(*args, steps=6, tol=5e-2, executor=client)
        rows = gait.find_gait("walk3", values=[0.2, 0.25], warmup=8, executor=client)
    np.testing.assert_array_equal(on_dask, serial)
    ref = gait.find_gait("walk3", values=[0.2, 0.25], warmup=8, executor="serial")
    assert [r["torso"] for r in rows] == [r["torso"] for r in ref]
    for a, b in zip(rows, ref):
        np.testing.assert_allclose(a["fixed_point"], b["fixed_point"], rtol=0, atol=1e-12)
        assert a["period"] == b["period"]


def test_sweep_chunks_and_keeps_order():
    out = sweep(divmod, [(i, 7) for i in range(50)], executor=ThreadPoolExecutor(3),
                chunksize=4, progress=False)
    assert out == [divmod(i, 7) for i in range(50)]


@pytest.mark.parametrize("bad", ["dask", 0.5, -2, object()])
def test_sweep_rejects_what_is_not_an_executor(bad):
    with pytest.raises(errors.SimulationError, match="executor="):
        resolve_executor(bad)


def test_a_pool_never_outnumbers_its_cases_and_a_fork_bomb_is_refused(monkeypatch):
    """executor=40 for 2 cases starts 2 processes; 10**6 is refused, naming the limit;
    the default pool has one worker per core this process may use."""
    from biped_course.sim import sweep as sw
    with pytest.raises(errors.SimulationError, match=r"executor=1000000: at most \d+ processes"):
        resolve_executor(10 ** 6)
    monkeypatch.setattr(sw, "local_cores", lambda: 16)           # 40 is within 4 x 16
    ex, n, owned = resolve_executor(40, tasks=2)
    try:
        assert n == 2 and ex._max_workers == 2 and owned
    finally:
        ex.shutdown()
    monkeypatch.setattr(sw, "local_cores", lambda: 3)
    ex, n, _ = resolve_executor(None, tasks=100)
    ex.shutdown()
    assert n == 3
    assert resolve_executor(None, tasks=1)[0] is None          # one task: in this process
    with pytest.raises(errors.SimulationError, match="at most 12 processes"):
        resolve_executor(13)


def test_what_cannot_reach_a_worker_is_named_before_the_pool_runs(walk3_cycle):
    """A lambda on a process pool, and a factory that is a string: a SimulationError that
    says what to pass instead, not a pickling traceback or a TypeError from a worker."""
    x_star, dirs = walk3_cycle
    with pytest.raises(errors.SimulationError, match="cannot be sent to worker processes"):
        sweep(lambda a: a, [(1,), (2,), (3,)], executor=2, progress=False)
    assert sweep(lambda a: a, [(1,), (2,)], executor="serial") == [1, 2]
    with pytest.raises(errors.SimulationError, match="system_factory = 'walk3'"):
        poincare.basin("walk3", x_star, dirs, ([0.0], [0.0]), steps=2)
    with pytest.raises(errors.SimulationError, match="chunksize"):
        sweep(divmod, [(1, 2)], executor=2, chunksize=0)

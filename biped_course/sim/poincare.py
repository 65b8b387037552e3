"""Poincare analysis of impact walkers (thesis 3.5, and beyond chapter 4).

The return map P takes the post-impact state of one step to the post-impact state of
the next (section at impact).  A period-one gait is a fixed point x* = P(x*), found by
Newton on P(x) - x; it is stable when the eigenvalues of dP/dx at x* lie inside the
unit circle.  Because every post-impact state lies on the reset image of the guard
surface, dP has one structural zero eigenvalue; the others are those of P restricted
to that surface, computed on the image of dP.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import docs
from ..errors import ConvergenceError, NoImpactError, SimulationError
from .hybrid import jacobian


@dataclass
class FixedPoint:
    """A period-one gait: a fixed point of the return map, and its stability.

    Parameters
    ----------
    x : ndarray
        Post-impact state of the periodic gait.
    eigenvalues : ndarray
        Eigenvalues of the return map on the section (n - 1 of them).
    period : float
        Step time [s].
    jacobian : ndarray
        dP/dx in the full state (central differences).
    eigenvalues_full : ndarray
        eig(dP/dx), with the structural ~0.
    step : float
        The finite-difference step used.
    iterations : int
        Newton iterations taken.
    residual : float
        max |P(x) - x| at the returned x.
    step_length : float, optional
        Distance covered by one step [m]; NaN if unknown.
    """
    x: np.ndarray                 # post-impact state of the periodic gait
    eigenvalues: np.ndarray       # of the return map on the section (n - 1 of them)
    period: float                 # step time [s]
    jacobian: np.ndarray          # dP/dx in the full state (central differences)
    eigenvalues_full: np.ndarray  # eig(dP/dx), with the structural ~0
    step: float                   # the finite-difference step used
    iterations: int
    residual: float               # |P(x) - x| at the returned x
    step_length: float = float("nan")

    @property
    def speed(self):
        """Walking speed = step length / period [m/s]."""
        return self.step_length / self.period

    @property
    def stable(self):
        return bool(np.all(np.abs(self.eigenvalues) < 1))

    @property
    def spectral_radius(self):
        return float(np.abs(self.eigenvalues).max())


def section_eigenvalues(J, rank_tol=1e-7):
    """Eigenvalues of dP restricted to the section.

    dP maps into the tangent space of the post-impact surface, spanned by its leading
    left singular vectors.

    Parameters
    ----------
    J : ndarray, shape (n, n)
        dP/dx in the full state.
    rank_tol : float, optional
        Singular values below ``rank_tol`` times the largest count as zero.

    Returns
    -------
    ndarray
        The eigenvalues on the section (at most n - 1).
    """
    U, s, _ = np.linalg.svd(J)
    r = int(np.sum(s > rank_tol * s[0]))
    r = min(r, len(s) - 1) if len(s) > 1 else r
    Ur = U[:, :r]
    return np.linalg.eigvals(Ur.T @ J @ Ur)


@docs.fill
def fixed_point(system, x0, tol=1e-10, max_iter=30, eps=1e-6, **phase_kw):
    """Period-one fixed point of ``system``'s return map, by Newton on P(x) - x.

    Parameters
    ----------
    system : HybridSystem
        Any :class:`~biped_course.sim.hybrid.HybridSystem`.
    x0 : array_like
        A guess of the post-impact state.
    tol : float, optional
        Convergence threshold on max |P(x) - x|.
    max_iter : int, optional
        Most Newton iterations.
    eps : float, optional
        Relative finite-difference step of the Jacobian.
    {phase_kw}

    Returns
    -------
    FixedPoint
        The gait, its eigenvalues, period and step length.

    Raises
    ------
    ConvergenceError
        When Newton does not converge (with the last residual).
    NoImpactError
        When a step on the way never ends in an impact.
    """
    def P(x):
        return system.return_map(x, **phase_kw)[0]
    x = system.check_state(x0, "x0").copy()
    res = np.inf
    for it in range(1, max_iter + 1):
        Px = P(x)
        F = Px - x
        res = float(np.abs(F).max())
        if res < tol:
            break
        J = jacobian(P, x, eps) - np.eye(len(x))
        dx = np.linalg.lstsq(J, -F, rcond=None)[0]
        # damped step: never move more than 0.2 in any coordinate at once
        scale = min(1.0, 0.2 / max(np.abs(dx).max(), 1e-300))
        x = x + scale * dx
    else:
        raise ConvergenceError(f"Newton on P(x) - x did not converge in {max_iter} iterations "
                           f"(residual {res:.3g}); try a better initial guess")
    J = jacobian(P, x, eps)
    ph = system.phase(x, 0.0, **phase_kw)
    sl = system.step_length(ph.x_event)
    return FixedPoint(x, section_eigenvalues(J), float(ph.t_event), J, np.linalg.eigvals(J),
                      eps, it, res, sl)


@docs.fill
def iterate(system, x0, steps, **phase_kw):
    """The sequence x_0, P(x_0), P^2(x_0), ... of post-impact states.

    Stops early when a step ends without an impact (a fall).

    Parameters
    ----------
    system : HybridSystem
        The system whose return map is iterated.
    x0 : array_like, shape (n,)
        Initial post-impact state.
    steps : int
        Most steps.
    {phase_kw}

    Returns
    -------
    ndarray, shape (k + 1, n)
        The states, x_0 first; k <= ``steps``.
    """
    xs = [system.check_state(x0, "x0")]
    for _ in range(steps):
        try:
            x, _ = system.return_map(xs[-1], **phase_kw)
        except NoImpactError:
            break
        xs.append(x)
    return np.array(xs)


def _basin_case(system_factory, x, steps, tol, x_star, phase_kw):
    """One cell of a basin: does the walker started at x come back to x*?"""
    system = system_factory()
    xs = iterate(system, x, steps, **phase_kw)
    return bool(len(xs) - 1 == steps and float(np.abs(xs[-1] - x_star).max()) < tol)


@docs.fill
def basin(system_factory, x_star, directions, amplitudes, steps=20, tol=1e-3,
          processes=None, executor=None, progress=None, **phase_kw):
    """Basin of attraction on a grid of perturbations x* + a1 d1 + a2 d2.

    Every cell is an independent simulation, run by :func:`~biped_course.sim.sweep.sweep`:
    on the local cores by default, in this process, or on any executor -- a Dask
    cluster's included (``executor=dask.distributed.Client(...)``).  The result is the
    same wherever it runs.

    Parameters
    ----------
    system_factory : callable
        Picklable, no arguments; builds the system in a worker process (e.g.
        ``gait.system_factory("walk3")``).
    x_star : ndarray, shape (n,)
        The fixed point.
    directions : pair of array_like
        The perturbation directions d1, d2.
    amplitudes : pair of array_like
        The 1-D grids a1, a2.
    steps : int, optional
        Steps to walk from each perturbed state.
    tol : float, optional
        How close to x* counts as returned.
    processes : int, optional
        Local worker processes (1: this process); kept for older calls, ``executor``
        says the same and more.
    {executor}
    progress : bool, optional
        A progress bar (default: for grids of more than 20 cells).
    {phase_kw}

    Returns
    -------
    ndarray of bool, shape (len(a1), len(a2))
        True where the walker returned to x* within ``steps`` steps.

    Raises
    ------
    SimulationError
        For a ``system_factory`` that is not callable, and as
        :func:`~biped_course.sim.sweep.sweep` does.
    """
    from .sweep import sweep
    if not callable(system_factory):
        raise SimulationError(f"system_factory = {system_factory!r}: give a function of no "
                              "arguments that builds the system, e.g. "
                              "gait.system_factory('walk3')")
    d1, d2 = (np.asarray(d, float) for d in directions)
    a1, a2 = (np.asarray(a, float) for a in amplitudes)
    cases = [(system_factory, x_star + u * d1 + v * d2, steps, tol, x_star, phase_kw)
             for u in a1 for v in a2]
    if executor is None and processes is not None:
        executor = processes
    out = sweep(_basin_case, cases, executor=executor, progress=progress, desc="basin")
    return np.array(out).reshape(len(a1), len(a2))

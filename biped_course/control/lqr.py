"""LQR on the linear replacement, thesis chapter 2.8.

The IO-linearized robot is m chains of integrators z' = Az z + Bz v (2.119); the state
feedback v = -K z (2.123) minimizes

    J = integral( z' Q z + v' R v + 2 z' N v ) dt          (2.128)

(the thesis writes z' N v; its Riccati equation (2.129) is the one of the 2 z' N v
form, which is what MATLAB's lqr and this module solve).  Weights follow Bryson's
rule (2.131): Q = diag(1 / z_max^2), R = diag(1 / v_max^2).
"""
from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from .. import docs
from ..errors import DesignError

#: (2.133): z = [y1, y1', y2, y2'] with y1 the torso and y2 the swing leg
THESIS_ZMAX = [0.1, 1.0, 0.1, 1.0]
THESIS_VMAX = [20.0, 20.0]
#: (2.134), printed
THESIS_K = np.array([[200.0, 20 * np.sqrt(2), 0.0, 0.0],
                     [0.0, 0.0, 40.0, 4 * np.sqrt(30)]])
#: (2.137), printed
THESIS_POLES = np.array([-59.9666, -59.1359, -10.1461, -2.0011])


@docs.fill
def weights(z_max, v_max):
    """Bryson's rule: Q = diag(1/z_max^2), R = diag(1/v_max^2)  (2.131).

    Parameters
    ----------
    {bounds}

    Returns
    -------
    Q, R : ndarray
        Diagonal weight matrices.

    Raises
    ------
    DesignError
        For a bound that is not a positive finite number, or an empty bound vector.
    """
    z_max, v_max = np.asarray(z_max, float), np.asarray(v_max, float)
    for name, v in (("z_max", z_max), ("v_max", v_max)):
        if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)) or np.any(v <= 0):
            raise DesignError(f"{name} = {v.tolist()}: every bound must be a positive number")
    return np.diag(1 / z_max ** 2), np.diag(1 / v_max ** 2)


@dataclass
class LQRResult:
    """An LQR design and the data it came from.

    Parameters
    ----------
    K : ndarray
        The gain (2.130).
    P : ndarray
        Solution of the Riccati equation (2.129).
    poles : ndarray
        Closed-loop poles eig(Az - Bz K) (2.135)-(2.136), sorted.
    Q, R, N : ndarray
        The weights of the cost (2.128).
    """
    K: np.ndarray          # gain (2.130)
    P: np.ndarray          # Riccati solution (2.129)
    poles: np.ndarray      # eig(Az - Bz K) (2.135)-(2.136)
    Q: np.ndarray
    R: np.ndarray
    N: np.ndarray

    def riccati_residual(self, A, B):
        """max |A'P + PA - (PB + N) R^-1 (B'P + N') + Q|  (2.129).

        Parameters
        ----------
        A, B : ndarray
            The system the design was made for.

        Returns
        -------
        float
            Largest absolute entry of the Riccati residual.
        """
        P, Q, R, N = self.P, self.Q, self.R, self.N
        res = A.T @ P + P @ A - (P @ B + N) @ np.linalg.solve(R, B.T @ P + N.T) + Q
        return float(np.abs(res).max())


def lqr(A, B, Q, R, N=None):
    """Solve (2.129) with scipy for the gain K = R^-1 (B'P + N') (2.130).

    Parameters
    ----------
    A : array_like, shape (n, n)
        System matrix.
    B : array_like, shape (n, m)
        Input matrix.
    Q : array_like, shape (n, n)
        State weight.
    R : array_like, shape (m, m)
        Input weight.
    N : array_like, shape (n, m), optional
        Cross weight of 2 z' N v; zero by default.

    Returns
    -------
    LQRResult
        The gain, the Riccati solution, the closed-loop poles and the weights.

    Raises
    ------
    DesignError
        If the shapes of the matrices do not fit.
    """
    A, B, Q, R = (np.asarray(M, float) for M in (A, B, Q, R))
    n, m = B.shape
    if A.shape != (n, n) or Q.shape != (n, n) or R.shape != (m, m):
        raise DesignError(f"shapes do not fit: A {A.shape}, B {B.shape}, Q {Q.shape}, "
                         f"R {R.shape}")
    N = np.zeros((n, m)) if N is None else np.asarray(N, float)
    if N.shape != (n, m):
        raise DesignError(f"N has shape {N.shape}, expected {(n, m)}")
    from scipy.linalg import solve_continuous_are     # (scipy.linalg: 0.4 s to import)
    P = solve_continuous_are(A, B, Q, R, s=N)
    K = np.linalg.solve(R, B.T @ P + N.T)
    poles = np.linalg.eigvals(A - B @ K)
    return LQRResult(K, P, np.sort_complex(poles), Q, R, N)


def linear_replacement_numeric(r):
    """(Az, Bz, Cz, Dz) of (2.115) as numpy arrays, for relative degrees r.

    One chain of r_i integrators per output, z = [y1, y1', ..., y2, y2', ...] (2.121);
    :func:`~biped_course.control.lie.linear_replacement` gives the same matrices in
    sympy.

    Parameters
    ----------
    r : int or sequence of int
        Relative degrees.

    Returns
    -------
    tuple of ndarray
        (Az, Bz, Cz, Dz).

    Raises
    ------
    DesignError
        If a relative degree is below 1.
    """
    r = [int(r)] if isinstance(r, numbers.Integral) else [int(v) for v in r]
    if any(v < 1 for v in r):
        raise DesignError(f"relative degrees must be >= 1, got {r}")
    n, m = sum(r), len(r)
    Az, Bz, Cz = np.zeros((n, n)), np.zeros((n, m)), np.zeros((m, n))
    start = 0
    for i, ri in enumerate(r):
        Az[start:start + ri - 1, start + 1:start + ri] += np.eye(ri - 1)
        Bz[start + ri - 1, i] = 1.0
        Cz[i, start] = 1.0
        start += ri
    return Az, Bz, Cz, np.zeros((m, m))


@docs.fill
def design(r, z_max, v_max, N=None):
    """LQR for the linear replacement of outputs with relative degrees r.

    Parameters
    ----------
    r : sequence of int
        Relative degrees of the outputs.
    {bounds}
    N : array_like, optional
        Cross weight of the cost (2.128).

    Returns
    -------
    LQRResult

    Raises
    ------
    DesignError
        If the bounds do not fit the linear replacement or are not positive.
    """
    Az, Bz, _, _ = linear_replacement_numeric(r)
    if len(z_max) != Az.shape[0]:
        raise DesignError(f"z_max has {len(z_max)} entries; the linear replacement has "
                         f"{Az.shape[0]} states")
    if len(v_max) != Bz.shape[1]:
        raise DesignError(f"v_max has {len(v_max)} entries; there are {Bz.shape[1]} inputs")
    Q, R = weights(z_max, v_max)
    return lqr(Az, Bz, Q, R, N)


def double_integrator_gain(q_pos, q_vel, r):
    """Closed-form LQR gain of the double integrator y'' = v.

    The cost is q_pos y^2 + q_vel y'^2 + r v^2, and the gain is
    K = [sqrt(q_pos/r), sqrt(q_vel/r + 2 sqrt(q_pos/r))].

    Parameters
    ----------
    q_pos, q_vel : float
        Weights of y and y'.
    r : float
        Weight of v.

    Returns
    -------
    ndarray, shape (2,)
        The gain K.
    """
    k1 = np.sqrt(q_pos / r)
    return np.array([k1, np.sqrt(q_vel / r + 2 * k1)])


def thesis_comparison():
    """The thesis's LQR numbers against what its weights really give (errata 3, 4).

    Returns
    -------
    dict
        ``K_from_printed_weights`` (both blocks [200, 20 sqrt 2]), ``K_with_z3max_0.5``
        (the printed second block [40, 4 sqrt 30]), ``K_printed``,
        ``poles_of_printed_K`` (the poles the printed K really gives),
        ``poles_printed`` and ``poles_from_printed_weights``.
    """
    printed_weights = design([2, 2], THESIS_ZMAX, THESIS_VMAX)
    z3 = design([2, 2], [0.1, 1.0, 0.5, 1.0], THESIS_VMAX)
    Az, Bz, _, _ = linear_replacement_numeric([2, 2])
    poles_printed_K = np.sort_complex(np.linalg.eigvals(Az - Bz @ THESIS_K))
    return {"K_from_printed_weights": printed_weights.K,
            "K_with_z3max_0.5": z3.K,
            "K_printed": THESIS_K,
            "poles_of_printed_K": poles_printed_K,
            "poles_printed": THESIS_POLES,
            "poles_from_printed_weights": printed_weights.poles}

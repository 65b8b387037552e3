"""The passive compass gait on a slope (Goswami, Thuilot and Espiau 1998), built as a
:class:`~biped_course.sim.hybrid.HybridSystem`: the smallest impact walker, used to check
the hybrid core and the Poincare analysis against published behaviour.

State x = [theta_ns, theta_s, dtheta_ns, dtheta_s]: the swing (non-support) and
support leg angles from the vertical.  Legs of mass m with their mass a from the foot
and b from the hip (l = a + b), hip mass m_H, slope gamma.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from .hybrid import HybridSystem

#: Goswami et al. 1998's standard parameters
GOSWAMI = {"m": 5.0, "m_H": 10.0, "a": 0.5, "b": 0.5, "gamma": np.deg2rad(3.0), "g": 9.8}


def compass_gait(m=5.0, m_H=10.0, a=0.5, b=0.5, gamma=np.deg2rad(3.0), g=9.8):
    """The compass gait as a :class:`~biped_course.sim.hybrid.HybridSystem`.

    Parameters
    ----------
    m, m_H : float
        Leg mass and hip mass [kg].
    a, b : float
        Distance of a leg's mass from the foot and from the hip [m] (l = a + b).
    gamma : float
        Slope [rad].
    g : float
        Gravity [m/s^2].

    Returns
    -------
    HybridSystem
        With ``step_length``; state x = [theta_ns, theta_s, dtheta_ns, dtheta_s].

    Raises
    ------
    ModelError
        For a mass or length that is not positive.
    """
    for name, v in (("m", m), ("m_H", m_H), ("a", a), ("b", b)):
        if not v > 0:
            raise ModelError(f"compass gait parameter {name}={v} must be positive")
    l = a + b

    def flow(t, x):
        # D(q) qdd + C(q, qd) qd + G(q) = 0, the 2 x 2 system solved in closed form
        tn, ts, dn, ds = x
        c, s = math.cos(ts - tn), math.sin(ts - tn)
        M11, M12, M22 = m * b * b, -m * l * b * c, (m_H + m) * l * l + m * a * a
        r1 = -m * l * b * s * ds * ds - m * b * g * math.sin(tn)
        r2 = m * l * b * s * dn * dn + (m_H * l + m * a + m * l) * g * math.sin(ts)
        det = M11 * M22 - M12 * M12
        return np.array([dn, ds, (M22 * r1 - M12 * r2) / det, (M11 * r2 - M12 * r1) / det])

    def guard(t, x):
        # the swing foot meets the slope when theta_ns + theta_s = -2 gamma
        return x[0] + x[1] + 2 * gamma

    def accept(t, x):
        return x[0] > x[1]                  # the swing leg ahead: not the legs passing

    def reset(x):
        tn, ts, dn, ds = x
        al = (tn - ts) / 2
        c2 = np.cos(2 * al)
        Qm = np.array([[-m * a * b, -m * a * b + (m_H * l * l + 2 * m * a * l) * c2],
                       [0.0, -m * a * b]])
        Qp = np.array([[m * b * (b - l * c2), m * l * (l - b * c2) + m * a * a + m_H * l * l],
                       [m * b * b, -m * b * l * c2]])
        dplus = np.linalg.solve(Qp, Qm @ np.array([dn, ds]))
        return np.array([ts, tn, dplus[0], dplus[1]])

    def check(t, x):
        if abs(x[1]) > np.pi / 2:
            return "fall"
        return None

    def step_length(x_event):
        return 2 * l * np.sin(abs(x_event[0] - x_event[1]) / 2)

    return HybridSystem(flow, guard, reset, accept=accept, check=check,
                        step_length=step_length, dead_time=0.05, t_max=3.0, method="DOP853",
                        rtol=1e-11, atol=1e-12, name="compass gait", dim=4)


#: recomputed passive period-one gait (thesis-notes.md reference data)
REFERENCE_FIXED_POINT = np.array([-0.3234, 0.2187, -0.3772, -1.0918])
REFERENCE_PERIOD = 0.7347
REFERENCE_EIGENVALUES = np.array([-0.1997 + 0.5445j, -0.1997 - 0.5445j, 0.1316])

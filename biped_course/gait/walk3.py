"""walk3: the three-link biped with torso, walking on Bezier virtual constraints.

The robot is the one of Grizzle, Abba and Plestan 2001 (preset ``threelink``: 1 m legs
of 5 kg, hip mass lumped into a 25 kg torso), in the physical convention.  The outputs
hold the torso at a lean and make the swing leg mirror the stance leg, leading it by
``lead`` late in the step so the foot lifts; the phase variable is the stance leg's
orientation, from pi - step_angle to pi + step_angle.  The gait starts right after an
impact (legs spread by 2 step_angle) on the constraints.  ``find_gait("walk3")`` scans
the torso lean and keeps the most stable limit cycle.
"""
import numpy as np

from ..control.outputs import bezier_outputs
from .registry import WalkerSpec, register

PI = np.pi


def outputs(step_angle=0.3, torso=0.2, lead=0.05):
    """Bezier constraints of degree 4, torso held and swing leg mirroring the stance leg.

    Parameters
    ----------
    step_angle : float, optional
        Half the range of the phase variable over a step [rad].
    torso : float, optional
        Torso lean to hold [rad].
    lead : float, optional
        How far the swing leg's fourth coefficient leads the mirror image [rad].

    Returns
    -------
    VirtualConstraints
        The outputs.
    """
    out = bezier_outputs(3, step_angle=step_angle, torso=torso, degree=4)
    out.alpha[1, 3] -= lead
    return out


def pose(step_angle=0.3, torso=0.2, lead=0.05):
    """Right after an impact: legs spread by 2 step_angle, both feet on the ground.

    Parameters
    ----------
    step_angle : float, optional
        Half the angle between the legs [rad].
    torso : float, optional
        Torso lean [rad].
    lead : float, optional
        Unused here; taken so that ``pose`` accepts the same design as ``outputs``.

    Returns
    -------
    ndarray, shape (3,)
        The pose in shape coordinates [rad].
    """
    a = step_angle
    return np.array([PI - a - torso, PI + a - torso, torso])


SPEC = register(WalkerSpec(
    name="walk3", dof=3, convention="physical", params="threelink", default=True,
    how="find_gait('walk3'): Bezier constraints from step angle 0.3 rad, torso lean "
        "scanned, swing leg leading by 0.05 rad late in the step",
    outputs=outputs, pose=pose,
    design={"step_angle": 0.3, "torso": 0.2, "lead": 0.05, "theta_dot": 1.0},
    zmax=[0.1, 1.0, 0.1, 1.0], vmax=[20.0, 20.0],
    sliders={"torso": ("torso lean", 0.0, 0.5, 0.01),
             "step_angle": ("step angle", 0.1, 0.45, 0.01)},
    search={"scan": "torso", "values": list(np.linspace(0.1, 0.3, 5)), "warmup": 20},
))

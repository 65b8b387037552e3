"""rabbit5: RABBIT, the five-link biped, walking on Bezier virtual constraints.

The robot is RABBIT (Chevallereau et al. 2003; preset ``rabbit``), in the physical
convention, with motors at the hips and knees.  The outputs keep the stance knee
straight, make the swing thigh mirror the stance leg and lead it, bend the swing knee
early in the step (up to 0.9 rad) and land it straight, and hold the torso at a lean.
The phase variable is the hip-to-foot line of the nearly straight stance leg.  The
thesis's own dof 5 never walked; this one walks (beyond the thesis, chapter 4).
"""
import numpy as np

from ..control.outputs import bezier_outputs
from .registry import WalkerSpec, register

PI = np.pi


def outputs(step_angle=0.25, torso=0.25):
    """Bezier constraints of degree 5 (see the module docstring).

    Parameters
    ----------
    step_angle : float, optional
        Half the range of the phase variable over a step [rad].
    torso : float, optional
        Torso lean to hold [rad].

    Returns
    -------
    VirtualConstraints
        The outputs.
    """
    a = step_angle
    out = bezier_outputs(5, step_angle=a, torso=torso, degree=5)
    out.alpha[1] = [PI + a, PI + a - 0.2, PI - a - 0.15, PI - a - 0.1, PI - a - 0.05, PI - a]
    out.alpha[2] = [0.0, 0.6, 0.9, 0.6, 0.2, 0.0]      # swing knee: bend early, land straight
    return out


def pose(step_angle=0.25, torso=0.25):
    """Right after an impact: straight legs spread by 2 step_angle, torso at its lean.

    Parameters
    ----------
    step_angle : float, optional
        Half the angle between the legs [rad].
    torso : float, optional
        Torso lean [rad].

    Returns
    -------
    ndarray, shape (5,)
        The pose in shape coordinates [rad].
    """
    a = step_angle
    return np.array([0.0, PI - a - torso, PI + a - torso, 0.0, torso])


SPEC = register(WalkerSpec(
    name="rabbit5", dof=5, convention="physical", params="rabbit", default=True,
    how="find_gait('rabbit5'): Bezier constraints from step angle 0.25 rad, knee bend "
        "0.9 rad mid-step, torso lean scanned",
    outputs=outputs, pose=pose,
    design={"step_angle": 0.25, "torso": 0.25, "theta_dot": 1.0},
    zmax=[0.1, 1.0] * 4, vmax=[20.0] * 4,
    sliders={"torso": ("torso lean", 0.0, 0.5, 0.01),
             "step_angle": ("step angle", 0.1, 0.45, 0.01)},
    search={"scan": "torso", "values": list(np.linspace(0.1, 0.3, 5)), "warmup": 20},
    gui_coords="relative",
))

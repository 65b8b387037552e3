"""walk3_hzd: the three-link biped on hybrid-invariant Bezier constraints.

The robot and the form of the constraints are those of :mod:`.walk3`; the first two
coefficient columns and theta_start come from the impact map
(:func:`~biped_course.control.hzd.invariant_outputs`, Westervelt, Grizzle and
Koditschek 2003), so an impact leaves y = 0, dy = 0 and the LQR has nothing to pull
back.  The walk starts on the fixed point of the hybrid zero dynamics.  The design
(step angle 0.3 rad, torso lean 0.3 rad, lead 0.05 rad) was picked by scanning the
HZD (:func:`~biped_course.control.hzd.zero_dynamics`): a period of 0.69 s,
delta_zero^2 = 0.715.
"""
from functools import lru_cache

from ..control import hzd
from ..model.loader import numeric_model
from ..model.presets import PRESETS
from . import walk3
from .registry import WalkerSpec, register


@lru_cache(maxsize=1)
def model():
    """The compiled three-link model (preset ``threelink``, physical convention).

    Returns
    -------
    NumericModel
        The model.
    """
    return numeric_model(3, PRESETS["threelink"]["params"], coords="shape",
                         convention="physical")


def outputs(step_angle=0.3, torso=0.3, lead=0.05):
    """walk3's constraints made impact invariant.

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
        The invariant outputs.
    """
    return hzd.invariant_outputs(model(), walk3.outputs(step_angle, torso, lead))


def start(step_angle=0.3, torso=0.3, lead=0.05):
    """The post-impact state of the HZD's periodic orbit.

    Parameters
    ----------
    step_angle, torso, lead : float, optional
        The design (see :func:`outputs`).

    Returns
    -------
    q0, dq0 : ndarray, shape (3,)
        Pose [rad] and velocity [rad/s] on the constraints.

    Raises
    ------
    DesignError
        When the zero dynamics have no periodic orbit for this design.
    """
    return hzd.periodic_state(model(), outputs(step_angle, torso, lead),
                              f"step_angle={step_angle}, torso={torso}, lead={lead}")


SPEC = register(WalkerSpec(
    name="walk3_hzd", dof=3, convention="physical", params="threelink",
    how="walk3's Bezier constraints made impact invariant (WGK 2003): alpha_0, alpha_1 "
        "from the impact map; starts on the HZD fixed point",
    outputs=outputs, start=start,
    design={"step_angle": 0.3, "torso": 0.3, "lead": 0.05},
    zmax=[0.1, 1.0, 0.1, 1.0], vmax=[20.0, 20.0],
    sliders={"torso": ("torso lean", 0.25, 0.4, 0.01),
             "step_angle": ("step angle", 0.24, 0.3, 0.01)},
))

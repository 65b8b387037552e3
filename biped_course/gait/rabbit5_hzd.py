"""rabbit5_hzd: RABBIT on hybrid-invariant Bezier constraints.

The robot and the form of the constraints are those of :mod:`.rabbit5`; the first two
coefficient columns and theta_start come from the impact map
(:func:`~biped_course.control.hzd.invariant_outputs`, Westervelt, Grizzle and
Koditschek 2003), so an impact leaves y = 0, dy = 0.  The walk starts on the fixed
point of the hybrid zero dynamics: period 0.51 s, 0.77 m/s, delta_zero^2 = 0.770.
"""
from functools import lru_cache

from ..control import hzd
from ..model.loader import numeric_model
from ..model.presets import PRESETS
from . import rabbit5
from .registry import WalkerSpec, register


@lru_cache(maxsize=1)
def model():
    """The compiled RABBIT model (preset ``rabbit``, physical convention).

    Returns
    -------
    NumericModel
        The model.
    """
    return numeric_model(5, PRESETS["rabbit"]["params"], coords="shape",
                         convention="physical")


def outputs(step_angle=0.25, torso=0.25):
    """rabbit5's constraints made impact invariant.

    Parameters
    ----------
    step_angle : float, optional
        Half the range of the phase variable over a step [rad].
    torso : float, optional
        Torso lean to hold [rad].

    Returns
    -------
    VirtualConstraints
        The invariant outputs.
    """
    return hzd.invariant_outputs(model(), rabbit5.outputs(step_angle, torso))


def start(step_angle=0.25, torso=0.25):
    """The post-impact state of the HZD's periodic orbit.

    Parameters
    ----------
    step_angle, torso : float, optional
        The design (see :func:`outputs`).

    Returns
    -------
    q0, dq0 : ndarray, shape (5,)
        Pose [rad] and velocity [rad/s] on the constraints.

    Raises
    ------
    DesignError
        When the zero dynamics have no periodic orbit for this design.
    """
    return hzd.periodic_state(model(), outputs(step_angle, torso),
                              f"step_angle={step_angle}, torso={torso}")


SPEC = register(WalkerSpec(
    name="rabbit5_hzd", dof=5, convention="physical", params="rabbit",
    how="rabbit5's Bezier constraints made impact invariant (WGK 2003): alpha_0, "
        "alpha_1 from the impact map; starts on the HZD fixed point",
    outputs=outputs, start=start,
    design={"step_angle": 0.25, "torso": 0.25},
    zmax=[0.1, 1.0] * 4, vmax=[20.0] * 4,
    sliders={"torso": ("torso lean", 0.22, 0.35, 0.01),
             "step_angle": ("step angle", 0.2, 0.26, 0.01)},
    gui_coords="relative",
))

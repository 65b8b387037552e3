"""thesis3: the thesis's own dof-3 settings, as printed.

Thesis convention and constants (2.132), the outputs (2.113) with q3ref = 0.16 pi and
q2ref = 5 pi/6, the printed gain K (2.134), and q0, dq0 of section 3.5.  As printed the
swing foot starts under the ground (erratum 5); with the thesis's impact rule
y_end <= 0 (2.75) the first impact fires at t = 0 and the robot then shuffles with
steps exactly as long as the dead zone (erratum 9).
"""
from ..control.lqr import THESIS_K
from ..control.outputs import thesis_outputs
from ..model.presets import PRESETS
from .registry import WalkerSpec, register


def outputs():
    """The outputs (2.113): y = [q3 - q3ref; q2 - q2ref].

    Returns
    -------
    ThesisOutputs
        The thesis's dof-3 outputs.
    """
    return thesis_outputs(3)


SPEC = register(WalkerSpec(
    name="thesis3", dof=3, convention="thesis", params="thesis3", default=True,
    how="the thesis's settings as printed: (2.113), (2.134), section 3.5",
    outputs=outputs, q0=PRESETS["thesis3"]["q0"], dq0=PRESETS["thesis3"]["dq0"],
    zmax=[0.1, 1.0, 0.5, 1.0], vmax=[20.0, 20.0], K=THESIS_K.tolist(),
    impact_rule="contact",
))

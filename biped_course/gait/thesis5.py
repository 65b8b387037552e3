"""thesis5: the thesis's dof-5 outputs (2.116) on a dof-5 model in its convention.

The thesis prints no dof-5 constants or references, so the parameters (preset
``thesis5``) and the references (:data:`~biped_course.control.outputs.THESIS_REFS`)
are ours.  Like the thesis's own dof 5 (chapter 4), it falls after a few steps.
"""
from ..control.outputs import thesis_outputs
from ..model.presets import PRESETS
from .registry import WalkerSpec, register


def outputs():
    """The outputs (2.116): y = [q1; q3 - q3ref; q4 - q4ref; q5 - q5ref].

    Returns
    -------
    ThesisOutputs
        The thesis's dof-5 outputs.
    """
    return thesis_outputs(5)


SPEC = register(WalkerSpec(
    name="thesis5", dof=5, convention="thesis", params="thesis5", default=True,
    how="the thesis's dof-5 outputs (2.116) with our references (the thesis prints "
        "none); the thesis's own dof 5 never walked (chapter 4)",
    outputs=outputs, q0=PRESETS["thesis5"]["q0"], dq0=[0.27, 0.0, 0.0, 0.0, 0.0],
    zmax=[0.1, 1.0] * 4, vmax=[20.0] * 4, impact_rule="contact", gui_coords="relative",
))

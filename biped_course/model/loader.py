"""The compiled model of a dof, straight from the disk cache.

``numeric_model(5)`` loads the generated modules of a model without importing sympy
when they are cached; only on a cache miss does it derive the model (once).  This is
the one module of the model layer that knows both sides: :mod:`.symbolic` (sympy) and
:mod:`.numeric` (numpy only).
"""
from __future__ import annotations

from . import codegen
from .checks import check_convention, check_dof
from .numeric import PARTS, NumericModel


def ensure_generated(dof, coords, convention, losses=False):
    """Load the generated modules of a model, generating them first if missing.

    On a cache miss the model is derived with sympy and its modules are written to
    the disk cache first.

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinates of the model.
    convention : {"physical", "thesis"}
        Model convention.
    losses : bool, optional
        The model with joint damping.

    Returns
    -------
    dict
        Part name (dynamics, kinematics, impact) -> imported module.

    Raises
    ------
    ModelError
        For an unsupported dof, coords or convention.
    """
    check_convention(convention)
    dof = check_dof(dof, coords)

    def sources():
        from .symbolic import derive
        return derive(dof, convention=convention, coords=coords, losses=losses).part_sources()
    return codegen.cached_modules(codegen.model_key(dof, coords, convention, losses), PARTS,
                                  sources)


def numeric_model(dof, params=None, coords="shape", convention="physical", losses=False):
    """The compiled model of a dof with a parameter set.

    Parameters
    ----------
    dof : int
        3 or 5 for the thesis's walkers; any odd dof >= 3 in shape coordinates, any
        dof >= 2 in relative coordinates.
    params : dict, optional
        Link parameters (l_i, m_i, J_i, c_i, g); None takes the default preset of the
        dof and convention (:func:`~biped_course.model.presets.default_params`).
    coords : {"shape", "relative"}
        Shape coordinates (2.22)-(2.24) or the DH relative chain (2.15)-(2.21).
    convention : {"physical", "thesis"}
        The rigid-body model, or the one that reproduces the thesis's printed
        matrices (errata 1 and 6).
    losses : bool, optional
        The model with joint damping b1.. (default 0) on the hips and knees
        (:func:`~biped_course.model.symbolic.derive`).

    Returns
    -------
    NumericModel
        Compiled D, C, G, h, B, accel, positions, energy, impact.

    Raises
    ------
    ModelError
        For an unsupported dof, coords or convention, or a bad parameter.
    """
    return NumericModel(ensure_generated(dof, coords, convention, losses), params)

"""The compiled model of a dof, straight from the disk cache.

``numeric_model(5)`` loads the generated modules of a model without importing sympy
when they are cached.  On a cache miss it copies them from the package when it ships
them (the registered walkers' models, :data:`SHIPPED_MODELS`), else derives the model
(once).  This is
the one module of the model layer that knows both sides: :mod:`.symbolic` (sympy) and
:mod:`.numeric` (numpy only).
"""
from __future__ import annotations

from .. import docs
from . import cache, shipped
from .checks import check_convention, check_dof
from .numeric import PARTS, NumericModel


@docs.fill
def ensure_generated(dof, coords, convention, losses=False):
    """Load the generated modules of a model, generating them first if missing.

    On a cache miss the modules are written to the disk cache first: copied from the
    package when it ships them for this derivation code
    (:func:`~biped_course.model.shipped.shipped_sources`), else derived with sympy.

    Parameters
    ----------
    {dof} {coords} {convention} {losses}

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

    key = cache.model_key(dof, coords, convention, losses)

    def sources():
        ready = shipped.shipped_sources(key)
        return derived_sources(dof, coords, convention, losses) if ready is None else ready
    return cache.cached_modules(key, PARTS, sources)


@docs.fill
def derived_sources(dof, coords="shape", convention="physical", losses=False):
    """Derive a model with sympy and generate its modules' sources.

    Parameters
    ----------
    {dof} {coords} {convention} {losses}

    Returns
    -------
    dict
        Part name -> module source.
    """
    from .symbolic import derive
    return derive(dof, convention=convention, coords=coords, losses=losses).part_sources()


#: the models shipped generated (:func:`write_shipped`), as (dof, coords, convention,
#: losses): those of the registered walkers, and the physical ones with joint losses
SHIPPED_MODELS = ((3, "shape", "physical", False), (3, "shape", "physical", True),
                  (3, "shape", "thesis", False), (5, "shape", "physical", False),
                  (5, "shape", "physical", True), (5, "shape", "thesis", False))


def write_shipped(folder=None):
    """Derive the models of :data:`SHIPPED_MODELS` and write them for the package.

    They go, with a manifest, into the package's ``model/generated/`` folder (or
    ``folder``).  Run it (``python -m biped_course generate --shipped``) after changing the
    derivation code; a test fails until it is run.

    Parameters
    ----------
    folder : path, optional
        The destination; :data:`~biped_course.model.shipped.SHIPPED` by default.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    models = {cache.model_key(dof, coords, convention, losses):
              derived_sources(dof, coords, convention, losses)
              for dof, coords, convention, losses in SHIPPED_MODELS}
    return shipped.write_shipped_sources(models, folder)


@docs.fill
def numeric_model(dof, params=None, coords="shape", convention="physical", losses=False):
    """The compiled model of a dof with a parameter set.

    Parameters
    ----------
    dof : int
        3 or 5 for the thesis's walkers; any odd dof >= 3 in shape coordinates, any
        dof >= 2 in relative coordinates.
    {params}
        Link parameters l_i, m_i, J_i, c_i, g (and b_j with losses).
    {coords} {convention} {losses}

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

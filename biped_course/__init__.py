"""biped_course: dynamics and control of planar walking robots, after a thesis that
built them with MATLAB's symbolic toolbox and Simulink.

Main entry points::

    sym = biped_course.derive(3)              # symbolic model (sympy), cached
    num = sym.numeric(params)                 # compiled callables
    num = biped_course.numeric_model(5)       # the same, straight from the disk cache
    from biped_course import gait, poincare   # walkers; return maps and fixed points

The package is layered, each layer importing only those before it:

* :mod:`biped_course.errors` and :mod:`biped_course.config` -- the exception
  hierarchy; the settings (``biped_course.settings``, read from the environment once);
* :mod:`biped_course.model` -- kinematics, Lagrange, impact, code generation, presets;
* :mod:`biped_course.control` -- Lie derivatives, outputs, LQR, the controller;
* :mod:`biped_course.sim` -- hybrid systems, the walker, its kernel, Poincare analysis;
* :mod:`biped_course.gait` -- one module per walker, and their registry;
* :mod:`biped_course.course` -- plots, the dashboard, the exercises' checks;
* :mod:`biped_course.cli` and :mod:`biped_course.bench` -- the command line, benchmarks.

Heavy modules (sympy) are imported on first use only.
"""
from .config import settings

__version__ = "0.1.0"

_LAZY = {
    "derive": ("model.symbolic", "derive"),
    "SymbolicModel": ("model.symbolic", "SymbolicModel"),
    "numeric_model": ("model.loader", "numeric_model"),
    "NumericModel": ("model.numeric", "NumericModel"),
    "rel2shape": ("model.kinematics", "rel2shape"),
    "shape2rel": ("model.kinematics", "shape2rel"),
    "preset": ("model.presets", "preset"),
    "PRESETS": ("model.presets", "PRESETS"),
    "FastModel": ("sim.kernel", "FastModel"),
    "poincare": ("sim.poincare", None),
    "widgets": ("course.widgets", None),
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    if name == "FAST":                 # the fast mode of CI (BIPED_COURSE_FAST=1), live
        return settings.fast
    if name in _LAZY:
        import importlib
        mod, attr = _LAZY[name]
        module = importlib.import_module(f"{__name__}.{mod}")
        value = module if attr is None else getattr(module, attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'biped_course' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_LAZY))

"""biped_course: dynamics and control of planar walking robots, after a thesis that
built them with MATLAB's symbolic toolbox and Simulink.

Main entry points::

    sym = biped_course.derive(3)              # symbolic model (sympy), cached
    num = sym.numeric(params)                 # compiled callables
    num = biped_course.numeric_model(5)       # the same, straight from the disk cache

Heavy modules (sympy) are imported on first use only.
"""
import os as _os

__version__ = "0.1.0"

#: Fast mode for CI (BIPED_COURSE_FAST=1): notebooks shorten horizons, never checks.
FAST = _os.environ.get("BIPED_COURSE_FAST") == "1"

_LAZY = {
    "derive": ("model", "derive"),
    "SymbolicModel": ("model", "SymbolicModel"),
    "numeric_model": ("numeric", "numeric_model"),
    "NumericModel": ("numeric", "NumericModel"),
    "rel2shape": ("kinematics", "rel2shape"),
    "shape2rel": ("kinematics", "shape2rel"),
    "preset": ("presets", "preset"),
    "PRESETS": ("presets", "PRESETS"),
}

__all__ = sorted(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        import importlib
        mod, attr = _LAZY[name]
        value = getattr(importlib.import_module(f"{__name__}.{mod}"), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'biped_course' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_LAZY))

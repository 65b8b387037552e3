"""The compiled closed-loop kernel of the walking simulator.

:mod:`.kernel_template` holds the RK4 integration of a swing phase under the
IO-linearizing LQR controller, written once for every model.  :func:`kernel` pastes a
model's generated ``D``, ``h`` and ``positions`` in front of it, writes the result to
the model's disk-cache folder (keyed by the template's hash) and imports it; numba
compiles it there once per machine (without numba, or with BIPED_COURSE_NO_NUMBA=1,
the same code runs as plain Python).
"""
from __future__ import annotations

import hashlib
from pathlib import Path

from ..model import codegen
from ..model.loader import ensure_generated

#: the kernel's status codes (:data:`kernel_template.RUNNING` ...)
STATUS = {0: "running", 1: "impact", 2: "fall", 3: "timeout", 4: "singular", 5: "diverged"}

TEMPLATE = Path(__file__).with_name("kernel_template.py")


def kernel(model):
    """Load the compiled kernel module of a model, writing it first if missing.

    Parameters
    ----------
    model : NumericModel
        The compiled model (:class:`~biped_course.model.numeric.NumericModel`).

    Returns
    -------
    module
        The kernel, with its ``flow``, ``rk4_phase`` and ``check_fall``.
    """
    losses = getattr(model, "losses", False)
    key = codegen.model_key(model.dof, model.coords, model.convention, losses)
    ensure_generated(model.dof, model.coords, model.convention, losses)
    folder = codegen.cache_dir(key)
    template = TEMPLATE.read_text()
    path = folder / f"kernel_{hashlib.sha1(template.encode()).hexdigest()[:10]}.py"

    def source():
        return (codegen.read_verified(folder / "dynamics.py").decode() + "\n"
                + codegen.read_verified(folder / "kinematics.py").decode() + "\n" + template
                + "\nD = jit(D)\nh = jit(h)\npositions = jit(positions)\n")
    name = f"biped_course_gen.{folder.parent.name}.{key}.{path.stem}"
    return SafeKernel(codegen.load_verified_module(path, name, source), path, name)


class SafeKernel:
    """A kernel module whose compiled functions recover from a broken numba cache.

    numba keeps the machine code of ``path``'s functions in ``__pycache__`` next to
    it; a truncated or garbled file there makes the first call of a function fail
    deep inside numba.  The first call of each function goes through here: on such a
    failure the kernel's numba cache files are removed, the module is imported afresh
    (so numba compiles again), one warning names the file, and the call is retried.
    After its first success a function is called directly.

    Parameters
    ----------
    module : module
        The imported kernel module.
    path : path
        Its file (numba's cache lives in ``__pycache__`` beside it).
    name : str
        The name it is imported under.
    """

    _OURS = (ArithmeticError, ValueError, IndexError)   # errors the kernel itself may raise

    def __init__(self, module, path, name):
        self._module, self._path, self._name = module, Path(path), name

    def __getattr__(self, attr):
        fn = getattr(self._module, attr)
        if not callable(fn) or not hasattr(fn, "py_func"):
            return fn                               # constants, or no numba

        def first_call(*args):
            try:
                out = fn(*args)
            except self._OURS:
                raise
            except Exception as exc:                # noqa: BLE001  (numba's cache loader)
                self._recompile(exc)
                out = getattr(self._module, attr)(*args)
            setattr(self, attr, getattr(self._module, attr))
            return out
        return first_call

    def _recompile(self, exc):
        import sys
        import warnings

        from ..errors import CacheWarning
        for f in (self._path.parent / "__pycache__").glob(f"{self._path.stem}.*.nb[ic]"):
            f.unlink(missing_ok=True)
        warnings.warn_explicit(f"numba cache of the kernel failed to load "
                               f"({type(exc).__name__}: {exc}); compiling again",
                               CacheWarning, filename=str(self._path), lineno=0)
        sys.modules.pop(self._name, None)
        self._module = codegen.load_module(self._path, self._name)

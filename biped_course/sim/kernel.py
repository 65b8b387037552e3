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
    key = codegen.model_key(model.dof, model.coords, model.convention)
    ensure_generated(model.dof, model.coords, model.convention)
    folder = codegen.cache_dir(key)
    template = TEMPLATE.read_text()
    path = folder / f"kernel_{hashlib.sha1(template.encode()).hexdigest()[:10]}.py"
    if not path.exists():
        src = ((folder / "dynamics.py").read_text() + "\n"
               + (folder / "kinematics.py").read_text() + "\n" + template
               + "\nD = jit(D)\nh = jit(h)\npositions = jit(positions)\n")
        codegen.write_atomic(path, src)
    return codegen.load_module(path, f"biped_course_gen.{folder.parent.name}.{key}.{path.stem}")

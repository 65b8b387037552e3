"""The gait layer: one module per walker, and the registry that lists them.

* :mod:`.walk3` -- the three-link biped with torso on Bezier virtual constraints;
* :mod:`.rabbit5` -- RABBIT, five links, knee bent mid-swing;
* :mod:`.walk3_hzd`, :mod:`.rabbit5_hzd` -- the same on hybrid-invariant constraints
  (hybrid zero dynamics, :mod:`biped_course.control.hzd`);
* :mod:`.thesis3`, :mod:`.thesis5` -- the thesis's own settings (2.113), (2.116).

``build(name)`` gives a ready :class:`~biped_course.sim.walker.Walker`, ``walk(name,
steps)`` walks it, ``find_gait(name)`` reproduces the search behind a gait, and
``optimize(name, speed=...)`` optimizes an HZD gait (:mod:`.optimizer`), and
``register(WalkerSpec(...))`` adds a walker (see docs/gaits.md, "Add a walker").
:mod:`.losses` walks a gait with joint damping: ``cost_of_transport``,
``peak_torque``, ``damping_walk``, ``damping_sweep``, ``largest_damping``,
``damping_limits``.

May import: :mod:`biped_course.errors`, :mod:`~biped_course.model`,
:mod:`~biped_course.control` and :mod:`~biped_course.sim`.
"""
from .registry import (WalkerSpec, build, clearance, default_walker, dofs, find_gait, gait,
                       names, on_constraints, register, spec, system_factory, unregister,
                       walk)
from . import walk3, rabbit5, thesis3, thesis5  # noqa: E402,F401  (they register)
from .losses import (cost_of_transport, damping_limits, damping_sweep, damping_walk,  # noqa: E402
                     largest_damping, peak_torque)
from . import walk3_hzd, rabbit5_hzd, rabbit5_optimized  # noqa: E402,F401
from .optimizer import optimize  # noqa: E402

__all__ = ["WalkerSpec", "build", "clearance", "default_walker", "dofs", "find_gait", "gait",
           "names", "on_constraints", "optimize", "register", "spec", "system_factory",
           "unregister", "walk",
           "cost_of_transport", "damping_limits", "damping_sweep", "damping_walk",
           "largest_damping", "peak_torque"]

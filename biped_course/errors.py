"""The package's exceptions: one base class, one subclass per kind of culprit.

Every error the package raises on purpose derives from :class:`BipedCourseError`, so
a caller (the command line, the dashboard) can tell "the input or the robot is at
fault" from a bug.  Each is also the built-in exception it was before the hierarchy
existed (``ValueError`` for bad input, ``RuntimeError`` for a computation that did
not reach its goal), so ``except ValueError`` keeps working.

This module imports nothing of the package: every layer may import it.
"""
from __future__ import annotations

import numpy as np


class BipedCourseError(Exception):
    """Base class of every error raised on purpose by biped_course."""


class ModelError(BipedCourseError, ValueError):
    """A model that cannot be built, or a state it cannot take.

    Raised for an unsupported dof, coordinates or convention, a parameter that is
    unknown, missing or not physical (a negative mass), or a state of the wrong
    length or with NaN in it.
    """


class DesignError(BipedCourseError, ValueError):
    """A controller that cannot be designed.

    Raised for outputs that do not fit the model, weights that are not positive, or a
    gain of the wrong shape.
    """


class SingularDecouplingError(DesignError):
    """The decoupling matrix L_g L_f h is singular.

    Input-output linearization fails there (2.107).  The exception carries the state
    ``q``, ``dq``, the condition number ``cond`` and the time ``t`` where it happened,
    as attributes of the same names.

    Parameters
    ----------
    q : array_like
        Configuration where the matrix is singular [rad].
    dq : array_like
        Velocities at that point [rad/s].
    cond : float
        Condition number of the decoupling matrix there.
    t : float, optional
        Simulation time when it happened [s]; None if not known.
    """

    def __init__(self, q, dq, cond, t=None):
        self.q, self.dq, self.cond, self.t = np.asarray(q), np.asarray(dq), cond, t
        when = "" if t is None else f" at t = {t:.4f} s"
        super().__init__(
            f"the decoupling matrix L_g L_f h is singular{when} (condition number "
            f"{cond:.3g}) at q = {np.round(self.q, 4).tolist()}: the outputs cannot be "
            "linearized there (2.107)")


class SimulationError(BipedCourseError, ValueError):
    """Simulation settings that cannot work.

    Raised for a sampling period or step time that is not positive, an unknown
    integrator, or no initial state.
    """


class IntegratorStepError(SimulationError):
    """The fixed RK4 step is too large for the closed loop's fastest stable mode."""


class NoImpactError(BipedCourseError, RuntimeError):
    """A return map evaluated from a state whose step never ends in an impact."""


class ConvergenceError(BipedCourseError, RuntimeError):
    """An iteration (Newton on the return map) that did not converge."""


class WalkerError(BipedCourseError, ValueError):
    """An unknown walker name, or a walker module that is incomplete."""


class SiteError(BipedCourseError, RuntimeError):
    """The course site could not be built.

    Raised for a notebook that failed to execute (the message names the notebook, the
    cell and its error), a folder with no notebooks, or a bad number of jobs or timeout.
    """


class GradingError(BipedCourseError, ValueError):
    """A notebook that cannot be released or graded.

    Raised for a file that is not a readable notebook, or a notebook with no instructor
    source of its name in ``notebooks/solutions/``.
    """


class CacheWarning(UserWarning):
    """A disk-cache entry was regenerated, or the cache moved to a temporary folder.

    Issued once per file that failed its check (edited, truncated, garbage, a numba
    cache that does not load), and once when the cache folder cannot be written.
    """

"""How a walk ended, as a type: :class:`StopReason` and :class:`Outcome`.

A walk never raises for what the robot does; it returns an :class:`Outcome` whose
``reason`` a program branches on (the dashboard colours its status line by it, the
command line reports it) and whose :meth:`Outcome.sentence` tells a person.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass


class StopReason(enum.Enum):
    """Why a walk stopped."""

    WALKED = "walked"                  #: all the steps asked for
    TSIM = "tsim"                      #: the simulated time Tsim ran out
    FALL = "fall"                      #: a point of the robot touched the ground
    TIMEOUT = "timeout"                #: a step took longer than tstep (stalled)
    SINGULAR = "singular"              #: the decoupling matrix became singular (2.107)
    DIVERGED = "diverged"              #: the state became non-finite
    STEP_TOO_LARGE = "step_too_large"  #: the RK4 step Ts is unstable or inaccurate
    INTERRUPTED = "interrupted"        #: stopped by the user (Ctrl-C, the dashboard's Stop)
    STALLED = "stalled"                #: the integrator made no progress (its reason kept)


@dataclass(frozen=True)
class Outcome:
    """The end of a walk.

    Parameters
    ----------
    reason : StopReason
        Why the walk stopped.
    step : int
        For WALKED the number of steps asked for; otherwise the (1-based) step in which
        the walk stopped.
    t : float
        Simulated time at the stop [s] (NaN where it does not apply).
    limit : float
        The bound that was reached: Tsim or tstep [s], the fall height [m], or the
        speed limit [rad/s] of a state that diverged.
    point : str
        FALL: the name of the point that touched (e.g. "torso end").
    role : str
        FALL: "hip" (the hip dropped too low), "swing foot" (through the ground ahead
        of the stance foot) or "" (another point hit the ground).
    error : Exception
        SINGULAR and STEP_TOO_LARGE: the error with its numbers (state, condition
        number, largest safe step); STALLED: what the integrator said.
    """

    reason: StopReason
    step: int = 0
    t: float = float("nan")
    limit: float = float("nan")
    point: str = ""
    role: str = ""
    error: Exception = None

    @property
    def ok(self):
        """True when the walk ran as long as asked (WALKED or TSIM)."""
        return self.reason in (StopReason.WALKED, StopReason.TSIM)

    @property
    def fell(self):
        return self.reason is StopReason.FALL

    def sentence(self):
        """The outcome in words.

        Returns
        -------
        str
            E.g. "the robot fell at step 2 (t = 0.810 s): the hip dropped below 0.5 m".
        """
        R = StopReason
        r, k = self.reason, self.step
        if r is R.WALKED:
            return f"walked the {k} steps asked for"
        if r is R.TSIM:
            return f"reached Tsim = {self.limit:g} s"
        if r is R.FALL:
            why = {"hip": f"the hip dropped below {self.limit:.3g} m",
                   "swing foot": "the swing foot went through the ground ahead of the "
                                 "stance foot"}.get(self.role, f"the {self.point} hit the ground")
            return f"the robot fell at step {k} (t = {self.t:.3f} s): {why}"
        if r is R.TIMEOUT:
            return (f"step {k} took longer than tstep = {self.limit:g} s (t = {self.t:.3f} s): "
                    "the robot stopped or stalled")
        if r is R.DIVERGED:
            return (f"step {k}: the state diverged at t = {self.t:.3f} s (not finite, or a "
                    f"joint rate above {self.limit:g} rad/s): a numerical blow-up, not a fall")
        if r is R.INTERRUPTED:
            return f"interrupted in step {k} (t = {self.t:.3f} s): the steps before it are kept"
        return f"step {k}: {self.error}"

    __str__ = sentence

"""Argument checks shared by the symbolic and the numeric side (no sympy here)."""
from __future__ import annotations

import numbers

from ..errors import ModelError

COORDS = ("shape", "relative")
#: the largest dof derive() accepts: seven links a leg and a torso (the derivation and
#: its generated code grow quickly with the dof)
MAX_DOF = 15
CONVENTIONS = ("physical", "thesis")


def check_dof(dof, coords="relative"):
    """Validate a dof / coords pair.

    Parameters
    ----------
    dof : int
        Number of links (degrees of freedom of the swing phase), >= 2.
    coords : {"shape", "relative"}
        Shape coordinates (2.22)-(2.24) need an odd dof (a torso).

    Returns
    -------
    int
        The dof.

    Raises
    ------
    ModelError
        Naming the culprit: a dof that is not an integer from 2 to :data:`MAX_DOF`,
        an even dof in shape coordinates, unknown coords.
    """
    if coords not in COORDS:
        raise ModelError(f"unsupported coords {coords!r}: use one of {COORDS}")
    if isinstance(dof, bool) or not isinstance(dof, numbers.Integral):
        raise ModelError(f"unsupported dof {dof!r}: dof must be an integer >= 2")
    if dof < 2:
        raise ModelError(f"unsupported dof {dof}: a walker needs at least 2 links")
    if dof > MAX_DOF:
        raise ModelError(f"unsupported dof {dof}: at most {MAX_DOF} links (MAX_DOF)")
    if coords == "shape" and dof % 2 == 0:
        raise ModelError(
            f"unsupported dof {dof} for coords='shape': shape coordinates (2.22)-(2.24) "
            "measure the legs from the torso, so they need a torso (odd dof: 3, 5, ...); "
            "use coords='relative'")
    return int(dof)


def check_convention(convention):
    """Validate a model convention.

    Parameters
    ----------
    convention : {"physical", "thesis"}
        The rigid-body model, or the one that reproduces the thesis's printed
        matrices.

    Returns
    -------
    str
        ``convention`` itself.

    Raises
    ------
    ModelError
        If ``convention`` is neither "physical" nor "thesis".
    """
    if convention not in CONVENTIONS:
        raise ModelError(f"unsupported convention {convention!r}: use one of {CONVENTIONS}")
    return convention

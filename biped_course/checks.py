"""Argument checks shared by the symbolic and the numeric side (no sympy here)."""
from __future__ import annotations

import numbers

COORDS = ("shape", "relative")
CONVENTIONS = ("physical", "thesis")


def check_dof(dof, coords="relative"):
    """Validate a dof / coords pair; raise ``ValueError`` naming the culprit."""
    if coords not in COORDS:
        raise ValueError(f"unsupported coords {coords!r}: use one of {COORDS}")
    if isinstance(dof, bool) or not isinstance(dof, numbers.Integral):
        raise ValueError(f"unsupported dof {dof!r}: dof must be an integer >= 2")
    if dof < 2:
        raise ValueError(f"unsupported dof {dof}: a walker needs at least 2 links")
    if coords == "shape" and dof % 2 == 0:
        raise ValueError(
            f"unsupported dof {dof} for coords='shape': shape coordinates (2.22)-(2.24) "
            "measure the legs from the torso, so they need a torso (odd dof: 3, 5, ...); "
            "use coords='relative'")
    return int(dof)


def check_convention(convention):
    if convention not in CONVENTIONS:
        raise ValueError(f"unsupported convention {convention!r}: use one of {CONVENTIONS}")
    return convention

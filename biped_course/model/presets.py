"""Parameter sets and initial states, as plain data a student can copy and edit.

Every preset is a dict with ``params`` (link parameters in the thesis's link order,
see :mod:`biped_course.model.kinematics`), the ``convention`` and ``coords`` it belongs to,
an initial state where one is published, and its ``source``.
"""
from __future__ import annotations

import copy
import math

from ..errors import ModelError

PI = math.pi

#: The thesis's constants (2.132): dof 3, l2 = l1, m2 = m1, J2 = J3 = J1.  The thesis
#: gives no g; 9.81 m/s^2 is assumed.  Initial state of section 3.5 (shape coordinates).
THESIS_DOF3 = {
    "dof": 3, "convention": "thesis", "coords": "shape",
    "params": {"l1": 1.0, "m1": 0.1, "J1": 0.3, "l3": 1.0, "m3": 0.3, "J3": 0.3,
               "g": 9.81},
    "q0": [0.93 * PI, 0.84 * PI, 0.16 * PI],
    "dq0": [0.27, -0.03, 0.00],
    "source": "thesis (2.132) and section 3.5 (q0 = [0.93, 0.84, 0.16] pi, "
              "dq0 = [0.27, -0.03, 0.00] rad/s); g assumed 9.81",
}

#: The same constants read as a rigid-body model (physical convention): every link's
#: centre of mass at its middle (c_i = l_i / 2), J_i about it.
PHYSICAL_DOF3 = {
    "dof": 3, "convention": "physical", "coords": "shape",
    "params": {"l1": 1.0, "m1": 0.1, "J1": 0.3, "c1": 0.5,
               "l2": 1.0, "m2": 0.1, "J2": 0.3, "c2": 0.5,
               "l3": 1.0, "m3": 0.3, "J3": 0.3, "c3": 0.5, "g": 9.81},
    "q0": [0.93 * PI, 0.84 * PI, 0.16 * PI],
    "dq0": [0.27, -0.03, 0.00],
    "source": "thesis constants (2.132), centres of mass at mid-link",
}

#: The three-link biped with torso of Grizzle, Abba and Plestan 2001 (IEEE TAC 46(1))
#: and Westervelt et al. 2007 (r = 1 m legs of 5 kg at r/2, hip mass 15 kg, torso mass
#: 10 kg at 0.5 m from the hip, g = 9.8), as rigid bodies: the legs are uniform rods
#: (J = m r^2 / 12; the original's point masses have J = 0), and the hip mass rides
#: on the torso, which is exact for a point mass at the joint: 25 kg with its CoM at
#: (10 * 0.5) / 25 = 0.2 m from the hip and J = 10 * 0.3^2 + 15 * 0.2^2 = 1.5 kg m^2.
THREE_LINK = {
    "dof": 3, "convention": "physical", "coords": "shape",
    "params": {"l1": 1.0, "m1": 5.0, "J1": 5.0 / 12, "c1": 0.5,
               "l2": 1.0, "m2": 5.0, "J2": 5.0 / 12, "c2": 0.5,
               "l3": 0.5, "m3": 25.0, "J3": 1.5, "c3": 0.2, "g": 9.8},
    "source": "Grizzle, Abba and Plestan 2001; Westervelt et al. 2007 (hip mass lumped "
              "into the torso, legs as uniform rods)",
}

#: RABBIT (Chevallereau et al. 2003, "RABBIT: a testbed for advanced control theory",
#: IEEE Control Systems Magazine 23(5)), the values used by Westervelt, Grizzle and
#: Koditschek 2003 ("Hybrid zero dynamics of planar biped walkers", IEEE TAC 48(1)):
#: tibia 0.4 m, 3.2 kg, 0.20 kg m^2, CoM 0.24 m from the knee; femur 0.4 m, 6.8 kg,
#: 0.47 kg m^2, CoM 0.11 m from the hip; torso 0.625 m, 12 kg, 1.33 kg m^2, CoM 0.24 m
#: from the hip; total 32 kg.  Link order: stance shin, stance thigh, swing thigh,
#: swing shin, torso.
RABBIT = {
    "dof": 5, "convention": "physical", "coords": "shape",
    "params": {"l1": 0.4, "m1": 3.2, "J1": 0.20, "c1": 0.24,
               "l2": 0.4, "m2": 6.8, "J2": 0.47, "c2": 0.11,
               "l3": 0.4, "m3": 6.8, "J3": 0.47, "c3": 0.11,
               "l4": 0.4, "m4": 3.2, "J4": 0.20, "c4": 0.24,
               "l5": 0.625, "m5": 12.0, "J5": 1.33, "c5": 0.24, "g": 9.81},
    # mid-stance: stance leg straight and vertical, swing knee bent, torso leaning 0.1 rad
    "q0": [0.0, PI - 0.1, PI - 0.1, 0.3, 0.1],
    "dq0": [0.0, 0.0, 0.0, 0.0, 0.0],
    "source": "Chevallereau et al. 2003 (IEEE CSM 23(5)); Westervelt, Grizzle and "
              "Koditschek 2003 (IEEE TAC 48(1))",
}

#: dof 5 in the thesis's convention: the thesis prints no dof-5 constants, so these
#: are ours: legs of two 0.5 m segments with the dof-3 masses and inertias.
THESIS_DOF5 = {
    "dof": 5, "convention": "thesis", "coords": "shape",
    "params": {"l1": 0.5, "m1": 0.1, "J1": 0.3, "l5": 1.0, "m5": 0.3, "J5": 0.3,
               "g": 9.81},
    "q0": [0.0, PI - 0.1, PI - 0.1, 0.3, 0.1],
    "dq0": [0.0, 0.0, 0.0, 0.0, 0.0],
    "source": "biped_course's choice (the thesis gives no dof-5 constants)",
}

#: Poses for the coordinate diagrams (chapter 1, thesis figs 2.3/2.4), shape
#: coordinates [rad].  dof 3: the thesis's initial pose of section 3.5.  dof 5: a
#: RABBIT-like pose early in a step, with every coordinate visibly non-zero and the
#: links apart (``RABBIT["q0"]`` has a straight stance knee and both thighs on one
#: line, which would hide two of the angles): stance knee bent 0.15 rad, stance foot a
#: little ahead of the hip, swing thigh behind it with its knee bent 0.7 rad, torso
#: leaning 0.2 rad forward.
FIGURE_POSES = {3: list(THESIS_DOF3["q0"]),
                5: [0.15, PI - 0.55, PI + 0.25, 0.7, 0.2]}

PRESETS = {"thesis3": THESIS_DOF3, "physical3": PHYSICAL_DOF3, "threelink": THREE_LINK,
           "rabbit": RABBIT,
           "thesis5": THESIS_DOF5}

_DEFAULTS = {(3, "thesis"): "thesis3", (3, "physical"): "physical3",
             (5, "physical"): "rabbit", (5, "thesis"): "thesis5"}


def default_preset(dof, convention="physical"):
    """Name the default preset of a dof and convention.

    Parameters
    ----------
    dof : int
        Number of links.
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    str or None
        The preset's key in :data:`PRESETS`, or None if there is none.
    """
    return _DEFAULTS.get((dof, convention))


def preset(name):
    """Return a deep copy of the named preset (edit it freely).

    Parameters
    ----------
    name : str
        A key of :data:`PRESETS`.

    Returns
    -------
    dict
        The preset: ``dof``, ``convention``, ``coords``, ``params``, ``source``, and
        ``q0``, ``dq0`` where published.

    Raises
    ------
    ModelError
        For an unknown preset name.
    """
    try:
        return copy.deepcopy(PRESETS[name])
    except KeyError:
        raise ModelError(f"unknown preset {name!r}: choose from {sorted(PRESETS)}") from None


def default_params(dof, convention="physical"):
    """The default parameter set of a model.

    dof 3 and 5 use the presets above.  Any other dof gets a generic walker: legs of
    total length 1 m split into equal segments of 5/k kg each (k segments a leg),
    uniform rods (J = m l^2 / 12, CoM mid-link), and for odd dof a 0.5 m, 10 kg torso.

    Parameters
    ----------
    dof : int
        Number of links.
    convention : {"physical", "thesis"}
        Model convention; the thesis convention has fewer parameters (no c_i).

    Returns
    -------
    dict
        Parameter name -> value: lengths [m], masses [kg], inertias [kg m^2],
        centre-of-mass distances [m], and g [m/s^2].
    """
    name = _DEFAULTS.get((dof, convention))
    if name is not None:
        return dict(PRESETS[name]["params"])
    torso = dof % 2 == 1
    k = (dof - 1) // 2 if torso else dof // 2
    out = {}
    seg = (1.0 / k, 5.0 / k)
    for i in range(1, dof + 1):
        l, m = (0.5, 10.0) if (torso and i == dof) else seg
        if convention == "thesis" and i not in (1, dof if torso else 1):
            continue
        out.update({f"l{i}": l, f"m{i}": m, f"J{i}": m * l * l / 12})
        if convention == "physical":
            out[f"c{i}"] = l / 2
    out["g"] = 9.81
    return out

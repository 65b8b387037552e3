"""Controller design in one call: outputs, relative degree, decoupling matrix, LQR.

This is what ``python -m biped_course design`` prints, and what the chapters and the
dashboard use to build a :class:`~biped_course.control.controller.Controller`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DesignError
from ..model.presets import PRESETS, default_preset
from . import lqr as lqr_mod
from .controller import Controller, pose_on_outputs
from .outputs import OutputFamily


def default_bounds(m):
    """z_max and v_max of (2.133), repeated for m outputs."""
    return [0.1, 1.0] * m, [20.0] * m


def make_outputs(dof, kind="thesis"):
    """The default outputs of a registered family (:meth:`OutputFamily.kinds`)."""
    return OutputFamily.family(kind).default(dof)


def reference_pose(dof, convention, outputs):
    """The pose the design is evaluated at: the preset's q0 with the outputs zeroed."""
    name = default_preset(dof, convention)
    q0 = PRESETS[name]["q0"] if name else None
    if q0 is None:
        raise DesignError(f"no reference pose for dof {dof}")
    return pose_on_outputs(outputs, q0)


def symbolic_relative_degree(sym, outputs):
    """Relative degrees by the algorithm of fig. 2.5a on f, g of (2.109)-(2.110)."""
    from .lie import biped_vector_fields, relative_degree
    xi, f, g, _ = biped_vector_fields(sym)
    return relative_degree(outputs.symbolic(sym.q), f, g, xi).r


@dataclass
class Design:
    model: object
    outputs: object
    relative_degree: list
    lqr: object
    reference_pose: np.ndarray
    decoupling_cond: float

    def controller(self, u_max=None, **kw):
        return Controller(self.model, self.outputs, self.lqr.K, u_max=u_max, **kw)

    def to_json(self):
        return {"relative_degree": [int(r) for r in self.relative_degree],
                "K": self.lqr.K.tolist(),
                "poles": [[float(p.real), float(p.imag)] for p in self.lqr.poles],
                "decoupling_cond": self.decoupling_cond,
                "reference_pose": self.reference_pose.tolist(),
                "riccati_residual": self.lqr.riccati_residual(
                    *lqr_mod.linear_replacement_numeric(self.relative_degree)[:2]),
                "outputs": self.outputs.names}


def design(dof=3, convention="physical", outputs="thesis", z_max=None, v_max=None,
           N=None, params=None, symbolic_check=True):
    """Outputs + relative degree + LQR for a dof-3 or dof-5 model (shape coordinates)."""
    from ..model.loader import numeric_model
    model = numeric_model(dof, params, coords="shape", convention=convention)
    out = make_outputs(dof, outputs) if isinstance(outputs, str) else outputs
    if symbolic_check:
        from ..model.symbolic import derive
        r = symbolic_relative_degree(derive(dof, convention=convention), out)
    else:
        r = out.relative_degree
    zd, vd = default_bounds(out.m)
    z_max = zd if z_max is None else list(z_max)
    v_max = vd if v_max is None else list(v_max)
    res = lqr_mod.design(r, z_max, v_max, N)
    q_ref = reference_pose(dof, convention, out)
    ctrl = Controller(model, out, res.K)
    return Design(model, out, r, res, q_ref, ctrl.decoupling_cond(q_ref))

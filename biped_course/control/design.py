"""Controller design in one call: outputs, relative degree, decoupling matrix, LQR.

This is what ``python -m biped_course design`` prints, and what the chapters and the
dashboard use to build a :class:`~biped_course.control.controller.Controller`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import docs
from ..errors import DesignError
from ..model.presets import PRESETS, default_preset
from . import lqr as lqr_mod
from .controller import Controller, pose_on_outputs
from .outputs import OutputFamily


def default_bounds(m):
    """z_max and v_max of (2.133), repeated for m outputs.

    Parameters
    ----------
    m : int
        Number of outputs.

    Returns
    -------
    z_max : list of float
        [0.1, 1.0] per output ([rad], [rad/s]).
    v_max : list of float
        20.0 per output.
    """
    return [0.1, 1.0] * m, [20.0] * m


@docs.fill
def make_outputs(dof, kind="thesis"):
    """The default outputs of a registered family (:meth:`OutputFamily.kinds`).

    Parameters
    ----------
    {dof}
    kind : str, optional
        Name of the output family.

    Returns
    -------
    OutputFamily
        The family's default outputs for ``dof``.

    Raises
    ------
    DesignError
        For an unknown family.
    """
    return OutputFamily.family(kind).default(dof)


@docs.fill
def reference_pose(dof, convention, outputs):
    """The pose the design is evaluated at: the preset's q0 with the outputs zeroed.

    Parameters
    ----------
    {dof} {convention}
    {outputs}
        They are zeroed.

    Returns
    -------
    ndarray, shape (dof,)
        The pose [rad].

    Raises
    ------
    DesignError
        If the default preset has no initial state q0.
    """
    name = default_preset(dof, convention)
    q0 = PRESETS[name]["q0"] if name else None
    if q0 is None:
        raise DesignError(f"no reference pose for dof {dof}")
    return pose_on_outputs(outputs, q0)


@docs.fill
def symbolic_relative_degree(sym, outputs):
    """Relative degrees by the algorithm of fig. 2.5a on f, g of (2.109)-(2.110).

    Parameters
    ----------
    sym : SymbolicModel
        The symbolic model.
    {outputs}

    Returns
    -------
    list of int
        Relative degree of each output.

    Raises
    ------
    DesignError
        If an output does not see the input.
    """
    from .lie import biped_vector_fields, relative_degree
    xi, f, g, _ = biped_vector_fields(sym)
    return relative_degree(outputs.symbolic(sym.q), f, g, xi).r


@docs.fill
@dataclass
class Design:
    """A controller design, as :func:`design` returns it.

    Parameters
    ----------
    {model} {outputs}
    relative_degree : list of int
        Relative degree of each output.
    lqr : LQRResult
        The LQR design on the linear replacement.
    reference_pose : ndarray
        The pose the design is evaluated at [rad].
    decoupling_cond : float
        Condition number of the decoupling matrix at that pose.
    """
    model: object
    outputs: object
    relative_degree: list
    lqr: object
    reference_pose: np.ndarray
    decoupling_cond: float

    def controller(self, u_max=None, **kw):
        """Build the design's :class:`Controller`.

        Parameters
        ----------
        {u_max}
        **kw
            Further keyword arguments of :class:`Controller` (``cond_max``).

        Returns
        -------
        Controller
            The closed loop with the design's model, outputs and gain.
        """
        return Controller(self.model, self.outputs, self.lqr.K, u_max=u_max, **kw)

    def to_json(self):
        """The design as plain data for JSON.

        Returns
        -------
        dict
            ``relative_degree``, ``K``, ``poles`` (as [re, im] pairs),
            ``decoupling_cond``, ``reference_pose``, ``riccati_residual`` and
            ``outputs`` (their names).
        """
        return {"relative_degree": [int(r) for r in self.relative_degree],
                "K": self.lqr.K.tolist(),
                "poles": [[float(p.real), float(p.imag)] for p in self.lqr.poles],
                "decoupling_cond": self.decoupling_cond,
                "reference_pose": self.reference_pose.tolist(),
                "riccati_residual": self.lqr.riccati_residual(
                    *lqr_mod.linear_replacement_numeric(self.relative_degree)[:2]),
                "outputs": self.outputs.names}


@docs.fill
def design(dof=3, convention="physical", outputs="thesis", z_max=None, v_max=None,
           N=None, params=None, symbolic_check=True):
    """Outputs + relative degree + LQR for a dof-3 or dof-5 model (shape coordinates).

    Parameters
    ----------
    dof : int, optional
        Number of links, 3 or 5.
    {convention}
    outputs : str or OutputFamily, optional
        An output family's name (its default outputs) or the outputs themselves.
    {bounds}
        Default :func:`default_bounds`.
    N : array_like, optional
        Cross weight of the LQR cost (2.128).
    {params}
    symbolic_check : bool, optional
        Compute the relative degree symbolically (fig. 2.5a) instead of taking the
        outputs' own.

    Returns
    -------
    Design
        The model, outputs, relative degree, LQR result, reference pose and the
        decoupling matrix's condition number there.

    Raises
    ------
    ModelError
        For a bad model or parameter set.
    DesignError
        For outputs, bounds or gain that do not fit, or no reference pose.
    """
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

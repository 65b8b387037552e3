"""Docstring text the package shares, written once and filled in at import.

The same descriptions recur across the package: the state q, dq, u, the model, the
outputs, the rimless wheel's alpha, gamma, l, g.  They live in :data:`BLOCKS`, and a
docstring names them by placeholder (the way pydy assembles its docstrings).  A line
of a docstring that holds nothing but placeholders, ``{q}`` or ``{q} {dq}``, is
replaced by the named blocks, indented like the line, when :func:`fill` decorates
the function or class at import, so ``help()``, :func:`inspect.getdoc`, numpydoc and
Sphinx see the full text.  Braces anywhere else in a docstring are left alone, and an
unknown name fails the import.

A block that is a parameter entry (``name : type`` then its description) gets
", optional" added to its type where the decorated function gives that parameter a
default, so one entry serves both.  Decorating a class fills its docstring and those
of the methods it defines.

This module imports nothing of the package (layer 0).
"""
from __future__ import annotations

import inspect
import re

_WHEEL = {
    "wheel_alpha": "alpha : float\n"
                   "    Half the angle between neighbouring spokes [rad], in (0, pi/2).",
    "wheel_gamma": "gamma : float\n    Slope [rad], in [0, alpha).",
    "wheel_l": "l : float\n    Spoke length [m].",
    "wheel_m": "m : float\n    Hub mass [kg] (the motion does not depend on it; the energies do).",
    "wheel_g": "g : float\n    Gravity [m/s^2].",
}

#: placeholder name -> text (numpydoc, unindented)
BLOCKS = {
    # the robot's state and model
    "q": "q : array_like, shape (n,)\n    Joint coordinates [rad].",
    "dq": "dq : array_like, shape (n,)\n    Joint velocities [rad/s].",
    "ddq": "ddq : array_like, shape (n,)\n    Joint accelerations [rad/s^2].",
    "u": "u : array_like, shape (n_inputs,)\n    Joint torques [N m]; None for none.",
    "model": "model : NumericModel\n    The compiled model.",
    "dof": "dof : int\n    Number of links.",
    "dof35": "dof : {3, 5}\n    Number of links.",
    "convention": 'convention : {"physical", "thesis"}\n'
                  "    Model convention: the rigid-body model, or the one that reproduces the\n"
                  "    thesis's printed matrices (errata 1 and 6).",
    "coords": 'coords : {"shape", "relative"}\n'
              "    Shape coordinates (2.22)-(2.24) or the DH relative chain (2.15)-(2.21).",
    "losses": "losses : bool\n"
              "    The model with joint damping b1.. (default 0) on the hips and knees\n"
              "    (:func:`~biped_course.model.symbolic.derive`).",
    "params": "params : dict, optional\n"
              "    Parameter set (name -> value); None takes the default preset of the dof and\n"
              "    convention (:func:`~biped_course.model.presets.default_params`).",
    "raises_state": "Raises\n------\nModelError\n"
                    "    For a state of the wrong length or with NaN or inf in it.",
    # outputs and controllers
    "outputs": "outputs : OutputFamily\n    The outputs.",
    "out": "out : VirtualConstraints\n    The constraints.",
    "invariant_out": "out : VirtualConstraints\n    Impact-invariant constraints "
                     "(:func:`~biped_course.control.hzd.invariant_outputs`).",
    "zeta_minus": "zeta_minus : float\n"
                  "    Pre-impact zeta = sigma^2 / 2 of the previous step; None for the fixed\n"
                  "    point zeta*.",
    "data": "data : dict\n    Gait data, as :meth:`~OutputFamily.to_data` writes it.",
    "output_terms": "y : ndarray, shape (m,)\n    The outputs [rad].\n"
                    "dy : ndarray, shape (m,)\n    Their rates H dq [rad/s].\n"
                    "H : ndarray, shape (m, n)\n    The output Jacobian dy/dq.\n"
                    "curvature : ndarray, shape (m,)\n    (dH/dt) dq [rad/s^2].",
    "u_max": "u_max : float or array_like, optional\n"
             "    Torque limit [N m], scalar or per input; None for no saturation.",
    "bounds": "z_max, v_max : sequence of float\n"
              "    Bounds for Bryson's rule (2.131): the largest acceptable value of each\n"
              "    state of z (outputs [rad], rates [rad/s]) and of each input v [rad/s^2].",
    # symbolic Lie derivatives
    "lie_h": "h : sympy.Expr or sympy.Matrix\n    Output(s): a scalar or a column.",
    "lie_f": "f : sequence of sympy.Expr\n    The drift vector field.",
    "lie_g": "g : sympy.Matrix\n    The input vector fields, one column per input.",
    "lie_x": "x : sequence of sympy.Symbol\n    The state variables.",
    # the rimless wheel
    **_WHEEL,
    "wheel": "\n".join(_WHEEL[k] for k in ("wheel_alpha", "wheel_gamma", "wheel_l",
                                            "wheel_g")),
    "wheel_raises": "Raises\n------\nModelError\n"
                    "    For bad parameters: a mass, length or gravity that is not positive,\n"
                    "    alpha outside (0, pi/2) or a slope outside [0, alpha).",
    # simulations and walks
    "phase_kw": "**phase_kw\n    Integrator settings (method, Ts, rtol, atol).",
    "res": "res : WalkResult\n    A walk.",
    "walker": "name : str\n    A registered walker name.",
    "walk_kw": "**kw\n    Further arguments of :meth:`~biped_course.sim.walker.Walker.walk`.",
    "executor": 'executor : None, "serial", int, Executor or dask Client, optional\n'
                "    Where the runs go (:func:`~biped_course.sim.sweep.resolve_executor`);\n"
                "    default: a process pool over the local cores.",
}

_LINE = re.compile(r"^(?P<indent>[ \t]*)(?P<keys>(?:\{\w+\}[ \t]*)+)$", re.MULTILINE)
_KEY = re.compile(r"\{(\w+)\}")
_ENTRY = re.compile(r"^(?P<names>\*{0,2}\w+(?:, \*{0,2}\w+)*)(?P<type> : .*)?$")


def _defaults(obj):
    """The names of the parameters of obj that have a default (empty if none)."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return set()
    return {p.name for p in sig.parameters.values() if p.default is not p.empty}


def _optional(text, defaults):
    """Add ", optional" to the type of each entry of text whose parameters have defaults."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = _ENTRY.match(line)
        if not (m and m["type"]) or line.endswith("optional"):
            continue
        if all(name in defaults for name in m["names"].split(", ")):
            lines[i] = line + ", optional"
    return "\n".join(lines)


def expand(doc, defaults=()):
    """Replace the placeholder lines of a docstring by their blocks.

    Parameters
    ----------
    doc : str or None
        The docstring as written (indented).
    defaults : collection of str, optional
        Parameters that have a default: their entries get ", optional".

    Returns
    -------
    str or None
        The docstring with the blocks filled in (None for None).

    Raises
    ------
    KeyError
        For a placeholder that names no block.
    """
    if not doc:
        return doc

    def block(match):
        keys = _KEY.findall(match["keys"])
        unknown = [k for k in keys if k not in BLOCKS]
        if unknown:
            raise KeyError(f"docstring placeholder(s) {unknown} name no block of "
                           "biped_course.docs.BLOCKS")
        text = _optional("\n".join(BLOCKS[k] for k in keys), set(defaults))
        return "\n".join(match["indent"] + ln if ln else "" for ln in text.splitlines())
    return _LINE.sub(block, doc)


def fill(obj):
    """Fill the placeholders of a function's or class's docstring (a decorator).

    For a class, also those of the methods, static and class methods and properties
    it defines.  Put it above ``@dataclass``, so that the signature is complete.

    Parameters
    ----------
    obj : function or type
        What to fill.

    Returns
    -------
    function or type
        ``obj`` itself, its docstrings filled.
    """
    if inspect.isclass(obj):
        for member in vars(obj).values():
            func = getattr(member, "__func__", member)
            if inspect.isfunction(func):
                func.__doc__ = expand(func.__doc__, _defaults(func))
            elif isinstance(member, property) and member.__doc__:
                member.__doc__ = expand(member.__doc__)
    obj.__doc__ = expand(obj.__doc__, _defaults(obj))
    return obj

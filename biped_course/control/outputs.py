"""Outputs (virtual constraints) y = H0 q - h_d(theta(q)), thesis (2.113), (2.116).

:class:`OutputFamily` is the interface every kind of output implements; the
controller (:mod:`.controller`), the compiled simulator kernel, :mod:`.design` and the
gait data all go through it, so a new family is one subclass.  Two families ship:

* the thesis's outputs, h = H0 q - q_ref: h_d is constant (a Bezier polynomial of
  degree 0).  For dof 3 (2.113): y = [q3 - q3ref; q2 - q2ref]; for dof 5 (2.116):
  y = [q1; q3 - q3ref; q4 - q4ref; q5 - q5ref].
* virtual constraints in the sense of Westervelt, Grizzle and Koditschek 2003:
  h_d is a Bezier polynomial of a monotone phase variable theta = c q + theta0, the
  stance leg's angle for example, normalized to s = (theta - theta_start) /
  (theta_end - theta_start) over a step.  These can swing the leg forward (errata 5).

All outputs depend on q only, so L_g h = 0 and each has relative degree 2:
y' = H(q) dq, y'' = H D^-1 (B u - C dq - G) + (dH/dt) dq.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from math import comb
from typing import ClassVar

import numpy as np

from .. import docs
from ..errors import DesignError

THESIS_REFS = {
    # dof 3 (2.132): torso lean and swing leg relative to the torso
    3: {"q3ref": 0.16 * np.pi, "q2ref": 5 * np.pi / 6},
    # dof 5: the thesis names torzoref, endqref, kneeref (3.4) but prints no values;
    # these are ours, in the spirit of dof 3
    5: {"q3ref": 5 * np.pi / 6, "q4ref": 0.3, "q5ref": 0.16 * np.pi},
}


@dataclass(frozen=True)
class KernelForm:
    """Outputs in the form the compiled simulator kernel evaluates.

    y = H0 q - sum_k alpha_k b_k(s), s = (c . q + theta0 - theta_start) /
    (theta_end - theta_start), with b_k the Bezier basis (one column of ``alpha``:
    constant references).  ``phase`` = [theta0, theta_start, theta_end].

    Parameters
    ----------
    H0 : ndarray, shape (m, n)
        Selection of the controlled combinations.
    alpha : ndarray, shape (m, M+1)
        Bezier coefficients [rad].
    c : ndarray, shape (n,)
        Phase-variable direction.
    phase : ndarray, shape (3,)
        [theta0, theta_start, theta_end] [rad].
    """
    H0: np.ndarray
    alpha: np.ndarray
    c: np.ndarray
    phase: np.ndarray


@docs.fill
class OutputFamily(ABC):
    """The interface of a family of outputs y = h(q) of relative degree 2.

    A subclass sets ``kind`` (the name stored in gait data) and implements
    :meth:`evaluate`, :meth:`symbolic`, :meth:`to_data`, :meth:`from_data` and
    :meth:`default`; :meth:`kernel_form` is optional (without it the simulator runs
    the Python controller instead of the compiled kernel).  Subclasses register
    themselves by ``kind``: :meth:`family` looks one up, :meth:`kinds` lists them.
    """

    kind: ClassVar[str] = ""
    _families: ClassVar[dict] = {}

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        if cls.__dict__.get("kind"):
            OutputFamily._families[cls.kind] = cls

    # -- registry ------------------------------------------------------------
    @staticmethod
    def kinds():
        """List the registered kinds.

        Returns
        -------
        list of str
            The kinds, sorted, e.g. ``['bezier', 'thesis']``.
        """
        return sorted(OutputFamily._families)

    @staticmethod
    def family(kind):
        """Look up the class registered for ``kind``.

        Parameters
        ----------
        kind : str
            A registered kind (:meth:`kinds`).

        Returns
        -------
        type
            The :class:`OutputFamily` subclass.

        Raises
        ------
        DesignError
            For an unknown kind.
        """
        try:
            return OutputFamily._families[kind]
        except KeyError:
            raise DesignError(f"unknown outputs {kind!r}: use one of "
                              f"{OutputFamily.kinds()}") from None

    @staticmethod
    def load(data, dof):
        """Outputs from gait data (a dict with ``kind``), by the registered family.

        Parameters
        ----------
        {data} {dof}

        Returns
        -------
        OutputFamily

        Raises
        ------
        DesignError
            For an unknown kind or outputs that do not fit the dof.
        """
        return OutputFamily.family(data["kind"]).from_data(data, dof)

    # -- what every family provides ------------------------------------------------
    m: int
    n: int
    names: list

    @property
    def relative_degree(self):
        """[2, ..., 2]: outputs of q alone have relative degree 2 (L_g h = 0)."""
        return [2] * self.m

    @abstractmethod
    def evaluate(self, q, dq):
        """Evaluate the outputs and the terms of their derivatives (2.100)-(2.105).

        The curvature (dH/dt) dq is the part of y'' that does not see qdd.

        Parameters
        ----------
        {q} {dq}

        Returns
        -------
        {output_terms}
        """

    def y(self, q):
        """The outputs y(q).

        Parameters
        ----------
        {q}

        Returns
        -------
        ndarray, shape (m,)
            y [rad].
        """
        q = np.asarray(q, float)
        return self.evaluate(q, np.zeros_like(q))[0]

    def H(self, q):
        """The output Jacobian dy/dq.

        Parameters
        ----------
        {q}

        Returns
        -------
        ndarray, shape (m, n)
            H(q).
        """
        q = np.asarray(q, float)
        return self.evaluate(q, np.zeros_like(q))[2]

    @abstractmethod
    def symbolic(self, q):
        """y(q) as sympy expressions, for display and the Lie-derivative engine.

        Parameters
        ----------
        q : sympy.Matrix
            The coordinate symbols.

        Returns
        -------
        sympy.Matrix, shape (m, 1)
            The outputs.
        """

    @abstractmethod
    def to_data(self):
        """Plain data (JSON-able dict with ``kind``) that :meth:`load` turns back.

        Returns
        -------
        dict
            The outputs' data.
        """

    @classmethod
    @abstractmethod
    def from_data(cls, data, dof):
        """The outputs that :meth:`to_data` wrote, for a dof-``dof`` model.

        Parameters
        ----------
        {data} {dof}

        Returns
        -------
        OutputFamily
        """

    @classmethod
    @abstractmethod
    def default(cls, dof):
        """A starting set of outputs of this family for a dof-``dof`` walker.

        Parameters
        ----------
        {dof}

        Returns
        -------
        OutputFamily
        """

    def kernel_form(self):
        """This family as a :class:`KernelForm`.

        Returns
        -------
        KernelForm
            The outputs' arrays for the compiled kernel.

        Raises
        ------
        NotImplementedError
            When the compiled kernel cannot evaluate this family (the default).
        """
        raise NotImplementedError(f"{type(self).__name__} has no kernel form")


def bezier(alpha, s):
    """Bezier polynomial sum_k alpha_k C(M,k) s^k (1-s)^(M-k) and two derivatives.

    Parameters
    ----------
    alpha : array_like, shape (m, M+1)
        Coefficients, one row per polynomial.
    s : float
        The argument, 0 to 1 over a step.

    Returns
    -------
    b, d1, d2 : ndarray, shape (m,)
        The polynomials and their first and second derivatives in s.
    """
    alpha = np.asarray(alpha, float)
    M = alpha.shape[1] - 1
    if M == 0:
        z = np.zeros(alpha.shape[0])
        return alpha[:, 0].copy(), z, z.copy()
    c0, c1, c2 = _binomials(M)
    sp = s ** np.arange(M + 1)
    sq = (1.0 - s) ** np.arange(M + 1)
    b = alpha @ (c0 * sp * sq[::-1])
    d1 = alpha[:, 1:] - alpha[:, :-1]
    dd1 = M * (d1 @ (c1 * sp[:M] * sq[M - 1::-1]))
    dd2 = (M * (M - 1) * ((d1[:, 1:] - d1[:, :-1]) @ (c2 * sp[:M - 1] * sq[M - 2::-1]))) \
        if M >= 2 else np.zeros(alpha.shape[0])
    return b, dd1, dd2


_BINOMIALS = {}


def _binomials(M):
    """The binomial coefficients C(deg, k), k = 0..deg, for deg = M, M - 1, M - 2."""
    if M not in _BINOMIALS:
        _BINOMIALS[M] = tuple(np.array([comb(d, k) for k in range(d + 1)], float)
                              for d in (M, M - 1, max(M - 2, 0)))
    return _BINOMIALS[M]


@docs.fill
@dataclass
class VirtualConstraints(OutputFamily):
    """Bezier virtual constraints y = H0 q - h_d(theta).

    theta = c . q + theta0, and h_d is a Bezier polynomial of
    s = (theta - theta_start) / (theta_end - theta_start) (Westervelt, Grizzle and
    Koditschek 2003).

    Parameters
    ----------
    H0 : array_like, shape (m, n)
        Selection of the controlled combinations.
    alpha : array_like, shape (m, M+1) or (m,)
        Bezier coefficients [rad]; one column (or a vector) for constant references.
    c : array_like, shape (n,), optional
        Phase-variable direction; zero by default.
    theta0 : float, optional
        Phase-variable offset [rad].
    theta_start, theta_end : float, optional
        Range of the phase variable over a step [rad].
    names : list of str, optional
        Output names; ``y1``, ``y2``, ... by default.

    Raises
    ------
    DesignError
        If ``alpha`` or ``c`` does not fit ``H0``, or the phase has no range while
        the references are not constant.
    """
    H0: np.ndarray
    alpha: np.ndarray
    c: np.ndarray = None
    theta0: float = 0.0
    theta_start: float = 0.0
    theta_end: float = 1.0
    names: list = field(default_factory=list)

    kind: ClassVar[str] = "bezier"

    def __post_init__(self):
        self.H0 = np.atleast_2d(np.asarray(self.H0, float))
        self.alpha = np.asarray(self.alpha, float)
        if self.alpha.ndim == 1:
            self.alpha = self.alpha[:, None]
        m, n = self.H0.shape
        if self.alpha.shape[0] != m:
            raise DesignError(f"alpha has {self.alpha.shape[0]} rows for {m} outputs")
        if self.c is None:
            self.c = np.zeros(n)
        self.c = np.asarray(self.c, float)
        if self.c.shape != (n,):
            raise DesignError(f"phase vector c has shape {self.c.shape}, expected ({n},)")
        if self.alpha.shape[1] > 1 and self.theta_end == self.theta_start:
            raise DesignError("theta_start == theta_end: the phase variable has no range")
        if not self.names:
            self.names = [f"y{i + 1}" for i in range(m)]

    @property
    def m(self):
        return self.H0.shape[0]

    @property
    def n(self):
        return self.H0.shape[1]

    def theta(self, q):
        """The phase variable theta = c . q + theta0.

        Parameters
        ----------
        {q}

        Returns
        -------
        float
            theta [rad].
        """
        return float(self.c @ q + self.theta0)

    def s(self, q):
        """The normalized phase s = (theta - theta_start) / (theta_end - theta_start).

        Parameters
        ----------
        {q}

        Returns
        -------
        float
            s: 0 at the start of a step, 1 at its end.
        """
        return (self.theta(q) - self.theta_start) / (self.theta_end - self.theta_start)

    def _hd(self, q):
        b, d1, d2 = bezier(self.alpha, self.s(q))
        k = 1.0 / (self.theta_end - self.theta_start)
        return b, d1 * k, d2 * k * k          # derivatives in theta

    def y(self, q):
        """The outputs y(q) = H0 q - h_d(theta) [rad]."""
        q = np.asarray(q, float)
        return self.H0 @ q - self._hd(q)[0]

    def H(self, q):
        """dy/dq = H0 - h_d'(theta) c'."""
        _, d1, _ = self._hd(np.asarray(q, float))
        return self.H0 - np.outer(d1, self.c)

    def evaluate(self, q, dq):
        """(y, dy, H, curvature), with (dH/dt) dq = -h_d''(theta) (c . dq)^2."""
        q, dq = np.asarray(q, float), np.asarray(dq, float)
        k = 1.0 / (self.theta_end - self.theta_start)
        b, d1, d2 = bezier(self.alpha, (self.c @ q + self.theta0 - self.theta_start) * k)
        H = self.H0 - (d1 * k)[:, None] * self.c
        th_dot = self.c @ dq
        return self.H0 @ q - b, H @ dq, H, (-k * k * th_dot * th_dot) * d2

    def symbolic(self, q):
        """y(q) as sympy expressions, of the coordinate symbols q."""
        import sympy as sp
        q = sp.Matrix(q)
        H0 = sp.Matrix(self.H0.tolist()).applyfunc(sp.nsimplify)
        theta = (sp.Matrix([self.c.tolist()]).applyfunc(sp.nsimplify) * q)[0] \
            + sp.nsimplify(self.theta0)
        M = self.alpha.shape[1] - 1
        s = (theta - self.theta_start) / (self.theta_end - self.theta_start) if M else 0
        hd = sp.Matrix([sum(sp.Float(self.alpha[i, k]) * comb(M, k) * s ** k * (1 - s) ** (M - k)
                            for k in range(M + 1)) for i in range(self.m)])
        return H0 * q - hd

    def copy(self, **changes):
        """A Bezier copy with some fields changed (``alpha=...``).

        Parameters
        ----------
        **changes
            Fields of :class:`VirtualConstraints` to replace.

        Returns
        -------
        VirtualConstraints
            The copy (always of this base class, also for a subclass).
        """
        kw = dict(H0=self.H0.copy(), alpha=self.alpha.copy(), c=self.c.copy(),
                  theta0=self.theta0, theta_start=self.theta_start,
                  theta_end=self.theta_end, names=list(self.names))
        kw.update(changes)
        return VirtualConstraints(**kw)

    def kernel_form(self):
        """A :class:`KernelForm` of contiguous copies of H0, alpha, c and the phase."""
        return KernelForm(np.ascontiguousarray(self.H0), np.ascontiguousarray(self.alpha),
                          np.ascontiguousarray(self.c),
                          np.array([self.theta0, self.theta_start, self.theta_end], float))

    def to_data(self):
        """Plain data: ``kind``, ``H0``, ``alpha``, ``c``, ``theta*`` and ``names``."""
        return {"kind": self.kind, "H0": self.H0.tolist(), "alpha": self.alpha.tolist(),
                "c": self.c.tolist(), "theta0": float(self.theta0),
                "theta_start": float(self.theta_start), "theta_end": float(self.theta_end),
                "names": list(self.names)}

    @classmethod
    def from_data(cls, data, dof):
        """The outputs :meth:`to_data` wrote; DesignError for another dof."""
        out = cls(np.array(data["H0"]), np.array(data["alpha"]), c=np.array(data["c"]),
                  theta0=data.get("theta0", 0.0), theta_start=data["theta_start"],
                  theta_end=data["theta_end"], names=data.get("names", []))
        if out.n != dof:
            raise DesignError(f"outputs written for dof {out.n}, not dof {dof}")
        return out

    @classmethod
    def default(cls, dof):
        """The starting Bezier outputs of :func:`bezier_outputs`."""
        return bezier_outputs(dof)


@docs.fill
class ThesisOutputs(VirtualConstraints):
    """The thesis's outputs h = H0 q - q_ref with constant references.

    (2.113) for dof 3, (2.116) for dof 5 (shape coordinates); a Bezier polynomial of
    degree 0.

    Parameters
    ----------
    {dof35}
    refs : dict, optional
        Overrides reference angles [rad] (names as in :data:`THESIS_REFS`).

    Raises
    ------
    DesignError
        For a dof other than 3 or 5, or an unknown reference name.
    """

    kind: ClassVar[str] = "thesis"

    def __init__(self, dof, refs=None):
        if dof not in THESIS_REFS:
            raise DesignError(f"the thesis defines outputs for dof 3 and 5, not {dof}")
        r = dict(THESIS_REFS[dof])
        if refs:
            unknown = set(refs) - set(r)
            if unknown:
                raise DesignError(f"unknown reference(s) {sorted(unknown)}; dof {dof} "
                                  f"has {sorted(r)}")
            r.update({k: float(v) for k, v in refs.items()})
        self.refs = r
        if dof == 3:
            H0 = [[0, 0, 1], [0, 1, 0]]
            alpha = [r["q3ref"], r["q2ref"]]
            names = ["q3 - q3ref (torso)", "q2 - q2ref (swing leg)"]
        else:
            H0 = [[1, 0, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1]]
            alpha = [0.0, r["q3ref"], r["q4ref"], r["q5ref"]]
            names = ["q1 (stance knee)", "q3 - q3ref (swing hip)", "q4 - q4ref (swing knee)",
                     "q5 - q5ref (torso)"]
        super().__init__(H0, alpha, names=names)

    def to_data(self):
        """``kind`` and ``refs`` (the reference angles)."""
        return {"kind": self.kind, "refs": dict(self.refs)}

    @classmethod
    def from_data(cls, data, dof):
        """The outputs :meth:`to_data` wrote (``refs`` optional)."""
        return cls(dof, data.get("refs"))

    @classmethod
    def default(cls, dof):
        """The thesis's outputs with the references of :data:`THESIS_REFS`."""
        return cls(dof)


def thesis_outputs(dof, refs=None):
    """The thesis's outputs, (2.113) for dof 3, (2.116) for dof 5: :class:`ThesisOutputs`."""
    return ThesisOutputs(dof, refs)


@docs.fill
def bezier_outputs(dof, step_angle=0.25, torso=0.1, degree=4, knee=0.35):
    """A starting point for walking gaits with Bezier virtual constraints.

    Shape coordinates, Westervelt et al. 2003.  The phase variable theta is the stance
    leg's orientation (hip -> stance foot, clockwise from up), which grows from
    pi - step_angle to pi + step_angle as the hip passes over the foot.

    dof 3: y = [q3 - torso; (q2 + q3) - h_d(theta)], the swing leg mirrors the stance
    leg: h_d goes from pi + step_angle to pi - step_angle.
    dof 5: the swing thigh mirrors the stance leg, the stance knee stays straight,
    the swing knee bends by ``knee`` mid-step to clear the ground, the torso is held.
    The coefficients are plain numbers to edit or optimize (:mod:`biped_course.gait`).

    Parameters
    ----------
    {dof35}
    step_angle : float, optional
        Half the range of the phase variable over a step [rad].
    torso : float, optional
        Torso angle to hold [rad].
    degree : int, optional
        Degree of the Bezier polynomials.
    knee : float, optional
        Largest bend of the swing knee, mid-step (dof 5) [rad].

    Returns
    -------
    VirtualConstraints

    Raises
    ------
    DesignError
        For a dof other than 3 or 5.
    """
    a = step_angle
    lin = np.linspace(np.pi + a, np.pi - a, degree + 1)
    if dof == 3:
        H0 = [[0, 0, 1], [0, 1, 1]]
        c = [1, 0, 1]
        alpha = [np.full(degree + 1, torso), lin]
        names = ["torso angle q3", "swing leg angle q2 + q3"]
    elif dof == 5:
        H0 = [[1, 0, 0, 0, 0], [0, 0, 1, 0, 1], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1]]
        c = [0.5, 1, 0, 0, 1]            # hip -> foot line of a nearly straight leg
        bend = knee * np.sin(np.linspace(0, np.pi, degree + 1)) ** 2
        alpha = [np.zeros(degree + 1), lin, bend, np.full(degree + 1, torso)]
        names = ["stance knee q1", "swing thigh angle q3 + q5", "swing knee q4", "torso q5"]
    else:
        raise DesignError(f"bezier_outputs are defined for dof 3 and 5, not {dof}")
    return VirtualConstraints(H0, alpha, c=c, theta_start=np.pi - a, theta_end=np.pi + a,
                              names=names)

"""Walkers as plain data, and the registry that lists them.

A walker is one module (:mod:`.walk3`, :mod:`.rabbit5`, :mod:`.thesis3`,
:mod:`.thesis5`) that defines a :class:`WalkerSpec` and passes it to :func:`register`:
the robot (dof, convention, link parameters), its outputs and their design
parameters, the post-impact pose and initial state, the LQR weights, the knobs of the
gait search, and what the dashboard offers for it.  The command line's ``--dof`` and
``--gait`` choices, the dashboard's menus and the default gait of each model come from
this registry, so a new walker is one new module and one :func:`register` call.
"""
from __future__ import annotations

import copy
import inspect
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..control import lqr
from ..control.outputs import OutputFamily, bezier
from ..errors import WalkerError
from ..model.loader import numeric_model
from ..model.presets import PRESETS
from ..sim.walker import Walker

_REGISTRY: dict = {}


@dataclass
class WalkerSpec:
    """Everything specific to one walker.

    Parameters
    ----------
    name : str
        The registry key ("walk3").
    dof, convention : int, str
        The model (shape coordinates): ``numeric_model(dof, params, convention=...)``.
    params : dict or str
        Link parameters, or the name of a preset of :mod:`biped_course.model.presets`.
    how : str
        One line: what the gait is and where it comes from.
    outputs : callable
        ``outputs(**design) -> OutputFamily``: the outputs for design parameters.
    design : dict
        The design parameters' values for this gait (keys are ``outputs``'s
        arguments; ``theta_dot`` is the initial phase rate instead).
    pose : callable, optional
        ``pose(**design) ->`` the post-impact pose; with it the initial state is that
        pose with a velocity on the constraints at phase rate ``design["theta_dot"]``.
    q0, dq0 : list, optional
        An explicit initial state (used when ``pose`` and ``start`` are None).
    start : callable, optional
        ``start(**design) -> (q0, dq0)``: the initial state itself (e.g. the fixed
        point of the hybrid zero dynamics); used before ``pose``.
    zmax, vmax : list
        LQR bounds (2.131); ``K`` a fixed gain instead (e.g. the printed (2.134)).
    K : list, optional
        A fixed LQR gain, used instead of designing one from ``zmax``, ``vmax``.
    u_max : float, optional
        Torque saturation [N m].
    impact_rule : {"crossing", "contact"}
        See :class:`~biped_course.sim.walker.Walker`.
    sliders : dict
        Design key -> (label, min, max, step): the dashboard's sliders for it.
    search : dict
        The gait search's knobs: ``scan`` (the design key scanned), ``values``, ``warmup``.
    gui_coords : {"shape", "relative"}
        Coordinates of q0, dq0 in the dashboard (the thesis's GUI took dof 5 relative).
    default : bool
        The default walker of its (dof, convention).
    """

    name: str
    dof: int
    convention: str
    params: object
    how: str
    outputs: Callable
    design: dict = field(default_factory=dict)
    pose: Callable = None
    start: Callable = None
    q0: list = None
    dq0: list = None
    zmax: list = None
    vmax: list = None
    K: list = None
    u_max: float = None
    impact_rule: str = "crossing"
    sliders: dict = field(default_factory=dict)
    search: dict = field(default_factory=dict)
    gui_coords: str = "shape"
    default: bool = False

    def output_args(self, design):
        """The design parameters that ``outputs`` takes (all but ``theta_dot``).

        Parameters
        ----------
        design : dict
            Design parameters.

        Returns
        -------
        dict
            ``design`` without ``theta_dot``.
        """
        return {k: v for k, v in design.items() if k != "theta_dot"}

    def gait(self, **design):
        """The gait as plain data (a dict :func:`build` accepts).

        Parameters
        ----------
        **design
            Design parameters to change.

        Returns
        -------
        dict
            ``name``, ``dof``, ``convention``, ``params``, ``outputs`` (as data),
            ``design``, ``zmax``, ``vmax``, ``K``, ``u_max``, ``impact_rule``, ``q0``,
            ``dq0`` and ``how``.

        Raises
        ------
        WalkerError
            For a design parameter the walker does not have.
        """
        d = {**self.design, **design}
        unknown = set(design) - set(self.design)
        if unknown:
            raise WalkerError(f"walker {self.name!r} has no design parameter(s) "
                              f"{sorted(unknown)}; it has {sorted(self.design)}")
        args = self.output_args(d)
        out = self.outputs(**args)
        if not isinstance(out, OutputFamily):
            raise WalkerError(f"walker {self.name!r}: outputs(**design) returned a "
                              f"{type(out).__name__}, not an OutputFamily (e.g. bezier(...))")
        if self.start is not None:
            start = self.start(**args)
            if not (isinstance(start, (tuple, list)) and len(start) == 2):
                raise WalkerError(f"walker {self.name!r}: start(**design) must return "
                                  "(q0, dq0)")
            q0, dq0 = (_state(v, self.dof, f"walker {self.name!r}: start's {w}")
                       for v, w in zip(start, ("q0", "dq0")))
        elif self.pose is not None:
            q0 = _state(self.pose(**args), self.dof, f"walker {self.name!r}: pose(**design)")
            dq0 = on_constraints(out, q0, d.get("theta_dot", 1.0))
        else:
            q0 = _state(self.q0, self.dof, f"walker {self.name!r}: q0")
            dq0 = _state(self.dq0, self.dof, f"walker {self.name!r}: dq0")
        return {"name": self.name, "dof": self.dof, "convention": self.convention,
                "params": copy.deepcopy(self.params), "outputs": out.to_data(),
                "design": d, "zmax": self.zmax, "vmax": self.vmax, "K": self.K,
                "u_max": self.u_max, "impact_rule": self.impact_rule,
                "q0": q0.tolist(), "dq0": dq0.tolist(), "how": self.how}


def register(spec):
    """Add a walker to the registry, replacing one of the same name.

    Parameters
    ----------
    spec : WalkerSpec
        The walker.

    Returns
    -------
    WalkerSpec
        ``spec`` itself.

    Raises
    ------
    WalkerError
        Naming the field, if ``spec`` is not a :class:`WalkerSpec`, its name is not a
        non-empty string, its dof or convention is not a model's, ``params`` is neither
        a dict of numbers nor a preset's name, ``outputs``, ``pose`` or ``start`` is not
        callable, a design key (or a slider's) is not an argument of ``outputs``, it
        has neither a pose function nor q0 and dq0, or neither zmax and vmax nor a
        gain K.  What only running them shows (outputs that return no
        :class:`~biped_course.control.outputs.OutputFamily`, a pose of the wrong
        length) is refused by :meth:`WalkerSpec.gait`, naming the walker.
    """
    if not isinstance(spec, WalkerSpec):
        raise WalkerError(f"register() takes a WalkerSpec, not {type(spec).__name__}")
    _check_spec(spec)
    if spec.pose is None and spec.start is None and (spec.q0 is None or spec.dq0 is None):
        raise WalkerError(f"walker {spec.name!r} needs a pose function or q0 and dq0 "
                          "(or a start function)")
    if spec.K is None and (spec.zmax is None or spec.vmax is None):
        raise WalkerError(f"walker {spec.name!r} needs zmax and vmax, or a gain K")
    _REGISTRY[spec.name] = spec
    return spec


def _state(v, n, what):
    """A walker's state vector, or a WalkerError naming ``what``."""
    try:
        a = np.asarray(v, float)
    except (TypeError, ValueError):
        raise WalkerError(f"{what} = {v!r} is not a vector of numbers") from None
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise WalkerError(f"{what} has shape {a.shape} or non-finite entries: expected "
                          f"{n} finite numbers (the dof-{n} model's coordinates)")
    return a


def _check_spec(s):
    """The checks :func:`register` can make without running the walker's functions."""
    from ..model.checks import check_convention
    if not isinstance(s.name, str) or not s.name.strip():
        raise WalkerError(f"WalkerSpec name = {s.name!r}: give the walker a name (a string)")
    if s.dof not in (3, 5) or isinstance(s.dof, bool):
        raise WalkerError(f"walker {s.name!r}: dof = {s.dof!r}; walkers are dof 3 or 5 "
                          "(shape coordinates)")
    try:
        check_convention(s.convention)
    except ValueError as exc:
        raise WalkerError(f"walker {s.name!r}: {exc}") from None
    if isinstance(s.params, str):
        if s.params not in PRESETS:
            raise WalkerError(f"walker {s.name!r}: params = {s.params!r} is no preset; "
                              f"choose from {sorted(PRESETS)} or give a dict")
    elif not (isinstance(s.params, dict) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool)
            for v in s.params.values())):
        raise WalkerError(f"walker {s.name!r}: params must be a preset's name or a dict "
                          "of numbers")
    for what in ("outputs", "pose", "start"):
        f = getattr(s, what)
        if (f is not None or what == "outputs") and not callable(f):
            raise WalkerError(f"walker {s.name!r}: {what} = {f!r} is not a function")
    try:
        sig = inspect.signature(s.outputs)
    except (TypeError, ValueError):
        sig = None
    if sig is not None and not any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values()):
        takes = set(sig.parameters)
        for where, keys in (("design", set(s.output_args(s.design))),
                            ("sliders", set(s.sliders) - {"theta_dot"})):
            unknown = sorted(keys - takes)
            if unknown:
                raise WalkerError(f"walker {s.name!r}: {where} key(s) {unknown} are not "
                                  f"arguments of outputs(); it takes {sorted(takes)}")
    if s.impact_rule not in ("crossing", "contact"):
        raise WalkerError(f"walker {s.name!r}: impact_rule = {s.impact_rule!r}: use "
                          "'crossing' or 'contact'")


def unregister(name):
    """Remove a walker from the registry.

    Parameters
    ----------
    name : str
        The walker's name; an unknown name is ignored.
    """
    _REGISTRY.pop(name, None)


def spec(name):
    """The :class:`WalkerSpec` registered as ``name``.

    Parameters
    ----------
    name : str
        A registered walker name.

    Returns
    -------
    WalkerSpec
        The walker.

    Raises
    ------
    WalkerError
        For an unknown name.
    """
    try:
        return _REGISTRY[name]
    except KeyError:
        raise WalkerError(f"unknown gait {name!r}: choose from {names()}") from None


def names(dof=None):
    """Registered walker names (of one dof), in registration order.

    Parameters
    ----------
    dof : int, optional
        Only walkers of this dof; None for all.

    Returns
    -------
    list of str
        The names.
    """
    return [n for n, s in _REGISTRY.items() if dof is None or s.dof == dof]


def dofs():
    """The dofs that have a walker, sorted.

    Returns
    -------
    list of int
        The dofs.
    """
    return sorted({s.dof for s in _REGISTRY.values()})


def default_walker(dof, convention="physical"):
    """The name of the default walker of a dof and convention.

    That is the one marked ``default``, else the first registered.

    Parameters
    ----------
    dof : int
        Number of links.
    convention : {"physical", "thesis"}
        Model convention.

    Returns
    -------
    str
        The walker's name.

    Raises
    ------
    WalkerError
        When there is no walker of that dof and convention.
    """
    cands = [s for s in _REGISTRY.values() if s.dof == dof and s.convention == convention]
    if not cands:
        raise WalkerError(f"no walker for dof {dof} in the {convention} convention: "
                          f"registered are {names()}")
    return next((s for s in cands if s.default), cands[0]).name


def on_constraints(out, q, theta_dot):
    """A velocity on the constraint surface (H dq = 0) with phase rate theta_dot.

    Parameters
    ----------
    out : VirtualConstraints
        The outputs (with a phase variable c . q + theta0).
    q : array_like, shape (n,)
        The pose [rad].
    theta_dot : float
        The phase rate c . dq [rad/s].

    Returns
    -------
    ndarray, shape (n,)
        dq [rad/s].
    """
    A = np.vstack([out.H(q), out.c])
    return np.linalg.solve(A, np.r_[np.zeros(out.m), theta_dot])


def gait(name):
    """The gait of a registered walker as plain data (a deep copy: edit it freely).

    Parameters
    ----------
    name : str
        A registered walker name.

    Returns
    -------
    dict
        The gait, as :meth:`WalkerSpec.gait` gives it.

    Raises
    ------
    WalkerError
        For an unknown name.
    """
    return spec(name).gait()


def build(name_or_gait, **changes):
    """A :class:`~biped_course.sim.walker.Walker` for a gait.

    Parameters
    ----------
    name_or_gait : str or dict
        A registered walker's name, or gait data (:func:`gait`).
    **changes
        Override gait entries: ``params``, ``u_max``, ``zmax``, ``vmax``, ``K`` ...
        (with ``K=None`` the LQR gain is designed from zmax and vmax).
        ``damping=b`` walks the model with losses, every joint damped by b
        [N m s/rad] (a number, or one per joint), known to the controller;
        ``plant_damping=b`` damps the plant alone, the controller keeping the model
        of ``damping`` (lossless by default): a model mismatch.

    Returns
    -------
    Walker
        With the gait data as ``walker.gait``.

    Raises
    ------
    WalkerError
        For an unknown name.
    ModelError, DesignError
        For parameters or outputs that do not fit.
    """
    g = gait(name_or_gait) if isinstance(name_or_gait, str) else copy.deepcopy(name_or_gait)
    g.update(changes)
    params = g["params"]
    params = PRESETS[params]["params"] if isinstance(params, str) else params
    damping, plant_damping = g.get("damping"), g.get("plant_damping")
    model = numeric_model(g["dof"], params, coords="shape", convention=g["convention"],
                          losses=damping is not None)
    if damping is not None:
        model = model.with_damping(damping)
    plant = None
    if plant_damping is not None:
        plant = numeric_model(g["dof"], model.params, coords="shape",
                              convention=g["convention"], losses=True).with_damping(plant_damping)
    out = OutputFamily.load(g["outputs"], g["dof"])
    K = (np.asarray(g["K"], float) if g.get("K") is not None else
         lqr.design(out.relative_degree, g["zmax"], g["vmax"]).K)
    w = Walker(model, out, K, u_max=g.get("u_max"), impact_rule=g.get("impact_rule", "crossing"),
               name=g.get("name", ""), plant=plant)
    w.gait = g
    return w


def walk(name="walk3", steps=10, **kw):
    """Walk a registered gait from its initial state: ``walk('rabbit5', 100)``.

    Parameters
    ----------
    name : str, optional
        A registered walker name.
    steps : int, optional
        The most steps to walk.
    **kw
        Further arguments of :meth:`~biped_course.sim.walker.Walker.walk`.

    Returns
    -------
    WalkResult
        The walk.
    """
    w = build(name)
    return w.walk(steps, w.gait["q0"], w.gait["dq0"], **kw)


def clearance(model, out, x_dead=0.0, samples=41):
    """Lowest swing-foot height along the constraint surface, and its profile.

    The height is the lowest for s in (0.05, 0.95) while the foot is ahead of the dead
    zone (x > x_dead); the profile is (s, foot x, foot y) -- a kinematic check, no
    simulation.  (A straight leg must scuff while the legs pass each other; that part
    is the dead zone's.)

    Parameters
    ----------
    model : NumericModel
        The compiled model.
    out : VirtualConstraints
        The outputs; H0 and c together must fix q.
    x_dead : float, optional
        The dead zone [m].
    samples : int, optional
        Number of values of s in [0, 1].

    Returns
    -------
    clearance : float
        The lowest swing-foot height [m]; inf if no sample qualifies.
    profile : ndarray, shape (samples, 3)
        Rows (s, foot x [m], foot y [m]).
    """
    A = np.vstack([out.H0, out.c])
    prof = []
    for s in np.linspace(0, 1, samples):
        th = out.theta_start + s * (out.theta_end - out.theta_start)
        q = np.linalg.solve(A, np.r_[bezier(out.alpha, s)[0], th - out.theta0])
        prof.append((s, *model.swing_foot(q)))
    prof = np.array(prof)
    inner = prof[(prof[:, 0] > 0.05) & (prof[:, 0] < 0.95) & (prof[:, 1] > x_dead)]
    return (float(inner[:, 2].min()) if len(inner) else float("inf")), prof


def _walker_system(gait_data):
    return build(gait_data).hybrid_system()


def system_factory(name_or_gait, **changes):
    """Make a picklable zero-argument callable that builds a walker's hybrid system.

    For sweeps that run in other processes (:func:`~biped_course.sim.poincare.basin`).

    Parameters
    ----------
    name_or_gait : str or dict
        A registered walker, or gait data.
    **changes
        Gait entries changed (as :func:`build` takes them).

    Returns
    -------
    functools.partial
        Calling it returns ``build(...).hybrid_system()``.
    """
    import functools
    g = gait(name_or_gait) if isinstance(name_or_gait, str) else copy.deepcopy(name_or_gait)
    g.update(changes)
    return functools.partial(_walker_system, g)


def _search_case(g, key, value, warmup):
    """One row of :func:`find_gait`: the gait data ``g`` walked and analysed."""
    from ..sim.poincare import fixed_point
    w = build(g)
    low, _ = clearance(w.model, w.outputs, w.x_dead)
    row = {key: float(value), "clearance": low}
    r = w.walk(warmup, g["q0"], g["dq0"], progress=False)
    row["walked"] = r.n_steps
    if r.n_steps == warmup and low > -1e-9:
        fp = fixed_point(w.hybrid_system(), r.x_final)
        row.update(fixed_point=fp.x, eigenvalues=fp.eigenvalues,
                   spectral_radius=fp.spectral_radius, period=fp.period, speed=fp.speed)
    return row


def find_gait(walker, values=None, warmup=20, executor=None, **design):
    """Reproduce the search behind a walker's gait (``walk3``, ``rabbit5``).

    For each value of the scanned design parameter (the walker's ``search["scan"]``,
    the torso lean for both): build the outputs, check the swing foot clears the
    ground, walk ``warmup`` steps from a post-impact state on the constraints, then
    find the period-one fixed point by Newton on the return map.  The values are
    independent: ``executor`` runs them in parallel
    (:func:`~biped_course.sim.sweep.sweep`: None for the local cores, a Dask client
    for a cluster), with the same rows as the serial scan.

    Parameters
    ----------
    walker : str or int
        A walker name, or a dof (its default physical walker).
    values : sequence of float, optional
        The values scanned (default: the walker's ``search["values"]``).
    warmup : int
        Steps walked before Newton.
    executor : None, "serial", int, Executor or dask Client, optional
        Where the values run; default the local cores (one value runs here).
    **design
        Other design parameters changed.

    Returns
    -------
    list of dict
        One row per value: the value (under the scanned key), ``clearance``,
        ``walked``, and where it walked ``fixed_point``, ``eigenvalues``,
        ``spectral_radius``, ``period``, ``speed``; the most stable first.

    Raises
    ------
    WalkerError
        For an unknown walker, or one without a gait search.
    """
    from ..sim.sweep import sweep
    name = default_walker(walker) if isinstance(walker, (int, np.integer)) else walker
    sp_ = spec(name)
    key = sp_.search.get("scan")
    if key is None:
        raise WalkerError(f"walker {name!r} has no gait search (search['scan'])")
    values = sp_.search.get("values") if values is None else values
    cases = [(sp_.gait(**{**design, key: float(v)}), key, v, warmup) for v in values]
    results = sweep(_search_case, cases, executor=executor, desc="gait search")
    return sorted(results, key=lambda r: r.get("spectral_radius", np.inf))

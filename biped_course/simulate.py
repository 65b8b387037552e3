"""The walking simulator (the thesis's TBiped, chapter 3.3): step by step, a swing
phase under the IO-linearizing LQR controller, the rigid impact, the leg swap.

    from biped_course.simulate import Walker
    w = Walker.from_gait("walk3")
    res = w.walk(steps=10)                 # fixed-step RK4, Ts = 1 ms (the thesis's)
    res.stop_reason, res.step_times, res.points

The fixed-step RK4 path runs a compiled kernel (numba, :mod:`kernel_template`); the
``solve_ivp`` methods use the generic :class:`~biped_course.hybrid.HybridSystem`.
"""
from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import codegen
from .control import Controller, SingularDecouplingError
from .hybrid import IVP_METHODS, HybridSystem, Phase
from .numeric import ensure_generated

STATUS = {0: "running", 1: "impact", 2: "fall", 3: "timeout", 4: "singular", 5: "diverged"}


class IntegratorStepError(ValueError):
    """The fixed RK4 step is too large for the closed loop's fastest stable mode."""


def rk4_amplification(z):
    """|R(z)| of the RK4 stability function R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24."""
    return np.abs(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)


def rk4_max_step(lam):
    """The largest h with |R(lam h)| <= 1 for a stable eigenvalue lam (Re < 0)."""
    lo, hi = 0.0, 10.0 / max(abs(lam), 1e-300)
    for _ in range(60):
        mid = (lo + hi) / 2
        if rk4_amplification(lam * mid) <= 1:
            lo = mid
        else:
            hi = mid
    return lo


def kernel(model):
    """The compiled closed-loop kernel of a model (written to the disk cache once,
    compiled by numba once per machine)."""
    key = codegen.model_key(model.dof, model.coords, model.convention)
    folder = codegen.cache_dir(key)
    ensure_generated(model.dof, model.coords, model.convention)
    template = (Path(__file__).parent / "kernel_template.py").read_text()
    path = folder / f"kernel_{hashlib.sha1(template.encode()).hexdigest()[:10]}.py"
    if not path.exists():
        src = ((folder / "dynamics.py").read_text() + "\n"
               + (folder / "kinematics.py").read_text() + "\n" + template
               + "\nD = jit(D)\nh = jit(h)\npositions = jit(positions)\n")
        codegen.write_atomic(path, src)
    return codegen.load_module(path, f"biped_course_gen.{folder.parent.name}.{key}.{path.stem}")


@dataclass
class Step:
    """One completed or interrupted step."""
    index: int
    t0: float
    duration: float
    status: str
    length: float = float("nan")      # stance-to-landing-foot distance [m]
    F: np.ndarray = None              # impact impulse [N s]
    friction_ratio: float = float("nan")


@dataclass
class WalkResult:
    """What a walk produced.  Samples every Ts: ``t``, ``q``, ``dq``, the controller's
    torques ``M`` and the saturated inputs ``u``, outputs ``y`` and ``dy``, ``cond``
    (of the decoupling matrix), ``step`` (index of the step a sample belongs to) and
    ``stance_x`` (world x of the stance foot).  ``points`` and ``cog`` are world
    positions, computed on first use."""
    walker: object
    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    M: np.ndarray
    u: np.ndarray
    y: np.ndarray
    dy: np.ndarray
    cond: np.ndarray
    step: np.ndarray
    stance_x: np.ndarray
    steps: list
    stop_reason: str
    fell: bool
    x_final: np.ndarray               # the state the next step would start from
    t_final: float
    stance_x_final: float
    wall_s: float = 0.0
    _points: np.ndarray = field(default=None, repr=False)

    @property
    def n_steps(self):
        """Completed steps (ended by an impact)."""
        return sum(1 for s in self.steps if s.status == "impact")

    @property
    def step_times(self):
        return np.array([s.duration for s in self.steps if s.status == "impact"])

    @property
    def step_lengths(self):
        return np.array([s.length for s in self.steps if s.status == "impact"])

    @property
    def impact_times(self):
        return np.array([s.t0 + s.duration for s in self.steps if s.status == "impact"])

    @property
    def period(self):
        """The last completed step's duration [s] (the gait's period once converged)."""
        st = self.step_times
        return float(st[-1]) if len(st) else float("nan")

    @property
    def speed(self):
        """Average walking speed over the completed steps [m/s]."""
        st = self.step_times
        return float(self.step_lengths.sum() / st.sum()) if len(st) else float("nan")

    @property
    def points(self):
        """World positions of p_0..p_n at every sample, shape (N, n+1, 2)."""
        if self._points is None:
            mdl = self.walker.model
            P = np.array([mdl.kin.positions(q, mdl.p) for q in self.q])
            P[:, :, 0] += self.stance_x[:, None]
            self._points = P
        return self._points

    @property
    def cog(self):
        """World centre of gravity (3.3) at every sample, shape (N, 2)."""
        mdl = self.walker.model
        c = np.array([mdl.kin.cog(q, mdl.p) for q in self.q])
        c[:, 0] += self.stance_x
        return c

    def summary(self):
        return {"steps": self.n_steps, "fell": self.fell, "stop_reason": self.stop_reason,
                "period": self.period, "speed": self.speed, "wall_s": self.wall_s,
                "t_final": self.t_final}


class Walker:
    """A biped under its controller, ready to walk (the thesis's TBiped).

    ``model``: a NumericModel (shape coordinates); ``outputs``: VirtualConstraints;
    ``K``: LQR gain; ``u_max``: torque saturation (None: none); ``x_dead``: the dead
    zone -- the swing foot's ground contacts count as impacts only once it is more
    than x_dead ahead of the stance foot, so the legs passing each other (where a
    straight leg scuffs the ground) is no false impact; ``fall_height``: the hip below
    this is a fall (default half the leg length); ``impact_rule``: 'crossing' (the
    foot's height crosses zero going down) or 'contact', the thesis's (2.75)
    y_end <= 0, which also fires on a foot that starts below the ground."""

    def __init__(self, model, outputs, K, u_max=None, x_dead=None, fall_height=None,
                 ground_tol=1e-3, cond_max=1e8, impact_rule="crossing", name=""):
        if model.coords != "shape":
            raise ValueError("the walker runs in shape coordinates; convert with "
                             "shape2rel / rel2shape")
        self.model, self.outputs = model, outputs
        self.controller = Controller(model, outputs, K, u_max=u_max, cond_max=cond_max)
        self.K = self.controller.K
        self.u_max = u_max
        leg = sum(model.params.get(f"l{i}", model.params["l1"]) for i in range(1, model.hip + 1))
        self.leg_length = leg
        self.x_dead = 0.05 * leg if x_dead is None else float(x_dead)
        self.fall_height = 0.5 * leg if fall_height is None else float(fall_height)
        self.ground_tol = float(ground_tol)
        self.cond_max = float(cond_max)
        if impact_rule not in ("crossing", "contact"):
            raise ValueError(f"impact_rule {impact_rule!r}: use 'crossing' or 'contact'")
        self.impact_rule = impact_rule
        self.name = name
        self._kernel = None

    # -- construction --------------------------------------------------------
    @classmethod
    def from_gait(cls, name_or_gait, **changes):
        """A walker for a gait preset of :mod:`biped_course.gait` (name or dict)."""
        from .gait import build
        return build(name_or_gait, **changes)

    def with_(self, **changes):
        """A copy with some of model / outputs / K / u_max / x_dead / fall_height
        changed."""
        kw = dict(model=self.model, outputs=self.outputs, K=self.K, u_max=self.u_max,
                  x_dead=self.x_dead, fall_height=self.fall_height,
                  ground_tol=self.ground_tol, cond_max=self.cond_max,
                  impact_rule=self.impact_rule, name=self.name)
        kw.update(changes)
        return Walker(**kw)

    # -- compiled pieces ------------------------------------------------------
    @property
    def kern(self):
        if self._kernel is None:
            self._kernel = kernel(self.model)
        return self._kernel

    def _args(self):
        if getattr(self, "_args_cache", None) is None:
            self._args_cache = self._make_args()
        return self._args_cache

    def _make_args(self):
        o, m = self.outputs, self.model
        umax = np.zeros(o.m) if self.u_max is None else \
            np.broadcast_to(np.asarray(self.u_max, float), (o.m,)).astype(float)
        return (np.asarray(m.p, float), np.ascontiguousarray(m.B, float),
                np.ascontiguousarray(o.H0), np.ascontiguousarray(o.alpha),
                np.ascontiguousarray(o.c), np.array([o.theta0, o.theta_start, o.theta_end]),
                np.ascontiguousarray(self.K), umax, self.cond_max)

    def flow(self, t, x, out=None):
        """dx/dt of the controlled swing phase.  Raises SingularDecouplingError."""
        out = np.empty(4 * self.outputs.m + 1) if out is None else out
        dx, st = self.kern.flow(np.asarray(x, float), *self._args(), out)
        if st == 4:
            n = self.model.dof
            raise SingularDecouplingError(x[:n], x[n:], out[-1], t)
        return dx

    def closed_loop_eigenvalues(self, x, eps=1e-6):
        """Eigenvalues of the linearized closed-loop flow at x (central differences)."""
        x = np.asarray(x, float)
        J = np.empty((len(x), len(x)))
        for i in range(len(x)):
            e = np.zeros(len(x))
            e[i] = eps * max(1.0, abs(x[i]))
            J[:, i] = (self.flow(0, x + e) - self.flow(0, x - e)) / (2 * e[i])
        return np.linalg.eigvals(J)

    def check_rk4_step(self, x, Ts):
        """Raise IntegratorStepError if fixed-step RK4 with Ts is unstable for a stable
        mode of the closed loop at x (|R(lam Ts)| > 1 with Re lam < 0)."""
        lam = self.closed_loop_eigenvalues(x)
        bad = [v for v in lam if v.real < 0 and rk4_amplification(v * Ts) > 1 + 1e-9]
        if bad:
            worst = max(bad, key=abs)
            h = min(rk4_max_step(v) for v in bad)
            raise IntegratorStepError(
                f"the RK4 step Ts = {Ts:g} s is too large for the closed loop: its mode "
                f"lambda = {worst:.4g} 1/s gives |R(lambda Ts)| = "
                f"{rk4_amplification(worst * Ts):.3g} > 1, so RK4 would diverge; "
                f"use Ts < {h:.3g} s")

    # -- one step --------------------------------------------------------------
    def _controller_samples(self, X):
        m = self.outputs.m
        CO = np.empty((len(X), 4 * m + 1))
        args = self._args()
        for k, x in enumerate(X):
            self.kern.flow(x, *args, CO[k])
        return CO

    def phase(self, x0, Ts=1e-3, tstep=2.0, method="rk4", rtol=1e-8, atol=1e-10):
        """One swing phase from x0: returns (Phase, controller samples CO, fell_point)."""
        x0 = np.asarray(x0, float)
        m = self.outputs.m
        sw, hip = self.model.swing_foot_index, self.model.hip
        if method.lower() == "rk4":
            N = int(np.ceil(tstep / Ts)) + 3
            T = np.empty(N)
            X = np.empty((N, len(x0)))
            CO = np.empty((N, 4 * m + 1))
            k, st, te, xe, pt = self.kern.rk4_phase(
                x0, Ts, tstep, *self._args(), sw, hip, self.x_dead, self.fall_height,
                self.ground_tol, self.impact_rule == "contact", T, X, CO)
            return Phase(T[:k].copy(), X[:k].copy(), STATUS[int(st)], float(te),
                         np.asarray(xe)), CO[:k].copy(), int(pt)
        if method not in IVP_METHODS:
            raise ValueError(f"unknown method {method!r}: use 'rk4' or one of {IVP_METHODS}")
        sysm = self.hybrid_system()
        try:
            ph = sysm.phase(x0, 0.0, method=method, Ts=Ts, rtol=rtol, atol=atol, t_max=tstep)
        except SingularDecouplingError as exc:
            ph = Phase(np.array([0.0]), x0[None, :], "singular", float(exc.t or 0.0), x0,
                       {"error": str(exc)})
        pt = -1
        if ph.status.startswith("fall:"):
            pt = int(ph.status.split(":")[1])
            ph.status = "fall"
        return ph, self._controller_samples(ph.x), pt

    def _fall_point(self, x):
        P = self.model.kin.positions(x[:self.model.dof], self.model.p)
        return int(self.kern.check_fall(P, self.model.swing_foot_index, self.model.hip,
                                        self.fall_height, self.ground_tol, self.x_dead))

    def hybrid_system(self):
        """This walker as a generic HybridSystem (for poincare and solve_ivp)."""
        n = self.model.dof
        sw = self.model.swing_foot_index
        kin, p = self.model.kin, self.model.p

        def guard(t, x):
            return kin.positions(x[:n], p)[sw, 1]

        def accept(t, x):
            return kin.positions(x[:n], p)[sw, 0] > self.x_dead

        def check(t, x):
            pt = self._fall_point(x)
            return f"fall:{pt}" if pt >= 0 else None

        hs = HybridSystem(self.flow, guard, self.reset, accept=accept, check=check,
                          t_max=2.0, method="rk4", Ts=1e-3, name=self.name)
        walker = self

        def phase(x0, t0=0.0, method=None, Ts=None, rtol=None, atol=None, t_max=None):
            method = method or "rk4"
            if method.lower() == "rk4":
                ph, _, _ = walker.phase(x0, Ts or 1e-3, t_max or 2.0, "rk4")
                ph.t = ph.t + t0
                ph.t_event += t0
                return ph
            return HybridSystem.phase(hs, x0, t0, method, Ts, rtol, atol, t_max)
        hs.phase = phase
        hs.step_length = lambda xe: float(kin.positions(xe[:n], p)[sw, 0])
        return hs

    def reset(self, x):
        """Impact map and relabelling (2.66)-(2.72) on x = [q; dq]."""
        n = self.model.dof
        r = self.model.impact(x[:n], x[n:])
        return np.concatenate([r.q, r.dq])

    # -- the walk ---------------------------------------------------------------
    def walk(self, steps=10, q0=None, dq0=None, Tsim=None, tstep=2.0, Ts=1e-3,
             method="rk4", rtol=1e-8, atol=1e-10, start=None, progress=None):
        """Walk up to ``steps`` steps (or ``Tsim`` seconds).  Starts from (q0, dq0), or
        continues a previous :class:`WalkResult` ``start``.  Never raises for what the
        robot does: a fall, a step longer than ``tstep``, a singular decoupling matrix,
        an RK4 step too large are reported in ``stop_reason``."""
        t_wall = time.perf_counter()
        n = self.model.dof
        if Ts <= 0 or not np.isfinite(Ts):
            raise ValueError(f"Ts = {Ts}: the sampling period must be positive")
        if tstep <= 0:
            raise ValueError(f"tstep = {tstep}: the longest step time must be positive")
        if start is not None:
            x = start.x_final.copy()
            t0, x_st, k0 = start.t_final, start.stance_x_final, len(start.steps)
        else:
            from .numeric import as_state
            if q0 is None or dq0 is None:
                raise ValueError("give q0 and dq0, or start= a previous result")
            x = np.concatenate([as_state(q0, n, "q0"), as_state(dq0, n, "dq0")])
            t0, x_st, k0 = 0.0, 0.0, 0
        Tsim = np.inf if Tsim is None else float(Tsim)
        bar = None
        if progress or (progress is None and steps >= 50):
            try:
                from tqdm.auto import tqdm
                bar = tqdm(total=steps, desc="walking", unit="step", leave=False)
            except ImportError:
                bar = None
        chunks, step_list = [], []
        stop, fell = f"walked the {steps} steps asked for", False
        for k in range(steps):
            if t0 >= Tsim:
                stop = f"reached Tsim = {Tsim:g} s"
                break
            if method.lower() == "rk4":
                try:
                    self.check_rk4_step(x, Ts)
                except IntegratorStepError as exc:
                    stop = f"step {k0 + k + 1}: {exc}"
                    break
                except SingularDecouplingError as exc:
                    stop = f"step {k0 + k + 1}: {exc}"
                    break
            ph, CO, pt = self.phase(x, Ts, min(tstep, Tsim - t0), method, rtol, atol)
            chunks.append((ph.t + t0, ph.x, CO, np.full(len(ph.t), k0 + k),
                           np.full(len(ph.t), x_st)))
            step = Step(k0 + k, t0, ph.t_event, ph.status)
            step_list.append(step)
            if ph.status == "impact":
                xe = ph.x_event
                r = self.model.impact(xe[:n], xe[n:])
                step.length = float(self.model.kin.positions(xe[:n], self.model.p)
                                    [self.model.swing_foot_index, 0])
                step.F, step.friction_ratio = r.F, r.friction_ratio
                x_st += step.length
                x = np.concatenate([r.q, r.dq])
                t0 += ph.t_event
                if bar is not None:
                    bar.update(1)
                continue
            t_at = t0 + ph.t_event
            x = ph.x_event
            t0 = t_at
            if ph.status == "fall":
                fell = True
                name = self.model.point_names[pt] if pt >= 0 else "a point"
                why = (f"the hip dropped below {self.fall_height:.3g} m"
                       if pt == self.model.hip else
                       "the swing foot went through the ground ahead of the stance foot"
                       if pt == self.model.swing_foot_index else f"the {name} hit the ground")
                stop = f"the robot fell at step {k0 + k + 1} (t = {t_at:.3f} s): {why}"
            elif ph.status == "timeout":
                stop = (f"reached Tsim = {Tsim:g} s" if t_at >= Tsim - 1e-12 else
                        f"step {k0 + k + 1} took longer than tstep = {tstep:g} s "
                        f"(t = {t_at:.3f} s): the robot stopped or stalled")
            elif ph.status == "singular":
                exc = SingularDecouplingError(x[:n], x[n:], CO[-1, -1], t_at)
                stop = f"step {k0 + k + 1}: {exc}"
            else:
                stop = f"step {k0 + k + 1}: the state diverged at t = {t_at:.3f} s"
            break
        if bar is not None:
            bar.close()
        return self._assemble(chunks, step_list, stop, fell, x, t0, x_st, start,
                              time.perf_counter() - t_wall)

    def _assemble(self, chunks, step_list, stop, fell, x, t0, x_st, start, wall):
        n, m = self.model.dof, self.outputs.m
        parts = [] if start is None else [(start.t, np.column_stack([start.q, start.dq]),
                                           np.column_stack([start.M, start.u, start.y,
                                                            start.dy, start.cond]),
                                           start.step, start.stance_x)]
        parts += chunks
        if parts:
            T = np.concatenate([c[0] for c in parts])
            X = np.concatenate([c[1] for c in parts])
            CO = np.concatenate([c[2] for c in parts])
            S = np.concatenate([c[3] for c in parts]).astype(int)
            XS = np.concatenate([c[4] for c in parts])
        else:
            T, X, CO = np.zeros(0), np.zeros((0, 2 * n)), np.zeros((0, 4 * m + 1))
            S, XS = np.zeros(0, int), np.zeros(0)
        steps = ([] if start is None else list(start.steps)) + step_list
        return WalkResult(self, T, X[:, :n], X[:, n:], CO[:, :m], CO[:, m:2 * m],
                          CO[:, 2 * m:3 * m], CO[:, 3 * m:4 * m], CO[:, 4 * m], S, XS,
                          steps, stop, fell, x, t0, x_st,
                          wall + (start.wall_s if start is not None else 0.0))

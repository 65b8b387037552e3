"""Command line: ``python -m biped_course {generate,design,walk,limit-cycle,bench} ...``.

The walkers and output families offered come from the registries
(:mod:`biped_course.gait`, :class:`~biped_course.control.outputs.OutputFamily`).

Every command can print JSON (``--json``); bad flags get a one-line error and exit
code 2.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import gait as gaits
from .control.outputs import OutputFamily
from .errors import BipedCourseError, DesignError
from .sim.hybrid import METHODS


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _model_args(p, dofs=None):
    p.add_argument("--dof", type=int, default=3, choices=dofs)
    p.add_argument("--convention", default="physical", choices=["physical", "thesis"])
    p.add_argument("--coords", default="shape", choices=["shape", "relative"])


def build_parser():
    """Build the command line's argument parser, one subcommand per task.

    Returns
    -------
    argparse.ArgumentParser
        The parser of ``python -m biped_course``.
    """
    ap = _Parser(prog="python -m biped_course",
                 description="biped_course: models, controllers and walks of planar bipeds")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    g = sub.add_parser("generate", help="write a model as standalone modules (thesis 3.2)")
    _model_args(g)
    g.add_argument("--out", required=True, help="output folder")
    g.add_argument("--no-cse", action="store_true", help="write expressions in full")
    g.add_argument("--outputs", default="thesis", choices=[*OutputFamily.kinds(), "none"],
                   help="the outputs written as outputs.py (default: the thesis's)")
    g.add_argument("--json", action="store_true")

    d = sub.add_parser("design", help="outputs, relative degree and LQR (thesis 2.6-2.8)")
    d.add_argument("--dof", type=int, default=3, choices=gaits.dofs())
    d.add_argument("--convention", default="physical", choices=["physical", "thesis"])
    d.add_argument("--outputs", default="thesis", choices=OutputFamily.kinds())
    d.add_argument("--zmax", type=float, nargs="+", help="z_max, (2.131); default (2.133)")
    d.add_argument("--vmax", type=float, nargs="+", help="v_max, (2.131); default (2.133)")
    d.add_argument("--json", action="store_true")

    w = sub.add_parser("walk", help="walk a registered gait (thesis 3.3, 3.5)")
    w.add_argument("--dof", type=int, default=3, choices=gaits.dofs())
    w.add_argument("--convention", default="physical", choices=["physical", "thesis"])
    w.add_argument("--gait", choices=gaits.names(),
                   help="a walker by name (default: the dof's default walker)")
    w.add_argument("--steps", type=int, default=10)
    w.add_argument("--method", default="rk4", choices=list(METHODS))
    w.add_argument("--Ts", type=float, default=1e-3)
    w.add_argument("--tstep", type=float, default=2.0)
    w.add_argument("--rtol", type=float, default=1e-8)
    w.add_argument("--atol", type=float, default=1e-10)
    w.add_argument("--save", help="write a .png (strobe) or .gif (animation)")
    w.add_argument("--json", action="store_true")

    lc = sub.add_parser("limit-cycle", help="fixed point and Poincare eigenvalues")
    lc.add_argument("--dof", type=int, default=3, choices=gaits.dofs())
    lc.add_argument("--gait", choices=gaits.names(),
                    help="a walker by name (default: the dof's default physical walker)")
    lc.add_argument("--warmup", type=int, default=20)
    lc.add_argument("--json", action="store_true")

    b = sub.add_parser("bench", help="benchmarks, as ratios to baselines timed alongside")
    b.add_argument("--json", action="store_true")
    b.add_argument("--only", nargs="*", help="names of benchmarks to run")
    return ap


def main(argv=None):
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments; None takes ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 on success, 2 when the input or the robot is at fault
        (the error is reported, not raised).

    Raises
    ------
    ValueError
        Raised inside for a bad ``--steps`` or a gait that does not walk its warm-up
        steps; caught and reported with exit status 2.
    """
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        if args.command == "generate":
            from .model.symbolic import derive
            sym = derive(args.dof, convention=args.convention, coords=args.coords)
            outputs = None
            if args.outputs != "none" and args.coords == "shape":
                try:
                    outputs = OutputFamily.family(args.outputs).default(args.dof)
                except DesignError:          # the family has no outputs for this dof
                    outputs = None
            files = [str(f) for f in sym.generate(args.out, cse=not args.no_cse,
                                                  outputs=outputs)]
            print(json.dumps({"files": files}) if args.json else "\n".join(files))
        elif args.command == "design":
            from .control.design import design
            res = design(args.dof, args.convention, args.outputs, args.zmax, args.vmax)
            out = res.to_json()
            if args.json:
                print(json.dumps(out))
            else:
                for k, v in out.items():
                    print(f"{k}: {v}")
        elif args.command == "walk":
            from .gait import build
            from .course.plots import save_walk
            if args.steps < 1:
                raise ValueError(f"--steps {args.steps}: walk at least one step")
            wk = build(args.gait or gaits.default_walker(args.dof, args.convention))
            res = wk.walk(args.steps, wk.gait["q0"], wk.gait["dq0"], tstep=args.tstep,
                          Ts=args.Ts, method=args.method, rtol=args.rtol, atol=args.atol,
                          progress=False)
            out = res.summary()
            out["gait"] = wk.name
            if args.save:
                import matplotlib
                matplotlib.use("Agg")
                out["saved"] = str(save_walk(res, args.save))
            print(json.dumps(out) if args.json else
                  "\n".join(f"{k}: {v}" for k, v in out.items()))
        elif args.command == "limit-cycle":
            from .gait import build
            from .sim.poincare import fixed_point
            wk = build(args.gait or gaits.default_walker(args.dof, "physical"))
            res = wk.walk(args.warmup, wk.gait["q0"], wk.gait["dq0"], progress=False)
            if res.n_steps < args.warmup:
                raise ValueError(f"the gait did not walk {args.warmup} steps: {res.stop_reason}")
            fp = fixed_point(wk.hybrid_system(), res.x_final)
            out = {"gait": wk.name, "fixed_point": fp.x.tolist(),
                   "eigenvalues": [[float(e.real), float(e.imag)] for e in fp.eigenvalues],
                   "eigenvalues_abs": np.abs(fp.eigenvalues).tolist(),
                   "period": fp.period, "speed": fp.speed, "fd_step": fp.step,
                   "newton_iterations": fp.iterations, "residual": fp.residual}
            print(json.dumps(out) if args.json else
                  "\n".join(f"{k}: {v}" for k, v in out.items()))
        elif args.command == "bench":
            from . import bench
            bench.main(as_json=args.json, names=args.only)
    except (BipedCourseError, ValueError, RuntimeError) as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0


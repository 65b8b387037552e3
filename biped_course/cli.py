"""Command line: ``python -m biped_course {generate,design,walk,limit-cycle,optimize,cache,bench,site} ...``.

The walkers and output families offered come from the registries
(:mod:`biped_course.gait`, :class:`~biped_course.control.outputs.OutputFamily`).

Every command can print JSON (``--json``); bad flags get a one-line error and exit
code 2.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

from . import gait as gaits
from .control.outputs import OutputFamily
from .errors import BipedCourseError, DesignError
from .sim.hybrid import METHODS
from .sim.outcomes import StopReason


class _Parser(argparse.ArgumentParser):
    #: errors as JSON on stdout too (set by :func:`main` when ``--json`` is given)
    json_errors = False

    def error(self, message):
        _error_json(message, 2, self.json_errors)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _error_json(message, status, as_json):
    """Under ``--json``, an error is also one JSON object on stdout: ``error``, ``status``."""
    if as_json:
        print(json.dumps({"error": str(message), "status": status}), flush=True)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that it ends as Ctrl-C does."""


_TERMINATED = {"seen": False}


def _on_sigterm(signum, frame):
    _TERMINATED["seen"] = True
    raise Terminated()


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
    g.add_argument("--out", help="output folder (required unless --shipped)")
    g.add_argument("--shipped", action="store_true",
                   help="instead, derive again the models the package ships generated "
                        "(biped_course/model/generated/), after a change to the derivation")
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
    w.add_argument("--dof", type=int, choices=gaits.dofs(),
                   help="the model's links (default 3; with --gait, the gait's)")
    w.add_argument("--convention", choices=["physical", "thesis"],
                   help="the model's convention (default physical; with --gait, the gait's)")
    w.add_argument("--gait", choices=gaits.names(),
                   help="a walker by name (default: the dof's default walker)")
    w.add_argument("--steps", type=int, default=10)
    w.add_argument("--method", default="rk4", choices=list(METHODS))
    w.add_argument("--Ts", type=float, default=1e-3)
    w.add_argument("--tstep", type=float, default=2.0)
    w.add_argument("--rtol", type=float, default=1e-8)
    w.add_argument("--atol", type=float, default=1e-10)
    w.add_argument("--save", help="write a .png (strobe) or .gif (animation)")
    w.add_argument("--keep-every", type=int, default=1, dest="keep_every",
                   help="keep every k-th sample (long walks); steps stay exact")
    w.add_argument("--json", action="store_true")

    lc = sub.add_parser("limit-cycle", help="fixed point and Poincare eigenvalues")
    lc.add_argument("--dof", type=int, choices=gaits.dofs(),
                    help="the model's links (default 3; with --gait, the gait's)")
    lc.add_argument("--gait", choices=gaits.names(),
                    help="a walker by name (default: the dof's default physical walker)")
    lc.add_argument("--warmup", type=int, default=20)
    lc.add_argument("--json", action="store_true")

    o = sub.add_parser("optimize", help="optimize an HZD gait for a speed (SLSQP on the "
                                         "hybrid zero dynamics)")
    o.add_argument("--dof", type=int, default=5, choices=[3, 5])
    o.add_argument("--gait", help="the HZD walker to start from (default: walk3_hzd for "
                                  "dof 3, rabbit5_hzd for dof 5)")
    o.add_argument("--speed", type=float, default=0.75, help="walking speed [m/s]")
    o.add_argument("--mu", type=float, default=0.6, help="friction coefficient")
    o.add_argument("--u-limit", type=float, default=150.0, dest="u_limit",
                   help="torque limit [N m]")
    o.add_argument("--clearance", type=float, default=0.02,
                   help="swing-foot clearance mid-step [m]")
    o.add_argument("--maxiter", type=int, default=60)
    o.add_argument("--verify", type=int, default=0, metavar="STEPS",
                   help="also walk this many steps in the simulator (RK4)")
    o.add_argument("--progress", action="store_true", help="one line per iteration (stderr)")
    o.add_argument("--json", action="store_true")

    c = sub.add_parser("cache", help="show (--info) or empty (--clear) the model cache")
    grp = c.add_mutually_exclusive_group()
    grp.add_argument("--info", action="store_true", help="what the cache holds (default)")
    grp.add_argument("--clear", action="store_true", help="remove every cache entry")
    c.add_argument("--json", action="store_true")

    b = sub.add_parser("bench", help="benchmarks, as ratios to baselines timed alongside")
    b.add_argument("--json", action="store_true")
    b.add_argument("--only", nargs="*", help="names of benchmarks to run")

    s = sub.add_parser("site", help="the course as a static HTML site, from the executed "
                                    "notebooks")
    s.add_argument("--out", required=True, help="the site's folder")
    s.add_argument("--fast", action="store_true",
                   help="execute in fast mode (BIPED_COURSE_FAST=1), as CI does")
    s.add_argument("--jobs", type=int, default=1, help="notebooks executed at once")
    s.add_argument("--timeout", type=float, default=600.0,
                   help="the longest one cell may run [s] (default 600)")
    s.add_argument("--allow-errors", action="store_true", dest="allow_errors",
                   help="build pages of notebooks that raise, showing the error")
    s.add_argument("--source", help="the repository to build from (default: the one "
                                    "the package was loaded from)")
    s.add_argument("--mathjax-url", dest="mathjax_url",
                   help="where the pages load MathJax 2.7 from (default: a copy in the site, "
                        "from jupyter-server-mathjax)")
    s.add_argument("--quiet", action="store_true", help="no line per notebook")
    s.add_argument("--json", action="store_true")

    r = sub.add_parser("release", help="write the student notebooks from the instructor's "
                                       "sources in notebooks/solutions/")
    r.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 when a student notebook is out of date")
    r.add_argument("--source", help="the repository (default: the one the package was "
                                    "loaded from)")

    gr = sub.add_parser("grade", help="grade one filled-in notebook against its source")
    gr.add_argument("notebook", help="the student's NN_name.ipynb")
    gr.add_argument("--timeout", type=float, default=60.0,
                    help="the longest one cell may run [s] (default 60); a cell that runs "
                         "longer fails, and so does every exercise after it")
    gr.add_argument("--full", action="store_true",
                    help="run in full mode (default: the fast mode of the tests)")
    gr.add_argument("--source", help="the repository holding the sources")
    gr.add_argument("--json", action="store_true")
    for parser, func in ((g, _generate), (d, _design), (w, _walk), (lc, _limit_cycle),
                         (o, _optimize), (c, _cache), (b, _bench), (s, _site),
                         (r, _release), (gr, _grade)):
        parser.set_defaults(func=func)
    return ap


def to_json(obj):
    """Write ``obj`` as JSON that a strict parser reads.

    NaN and infinities become null, numpy scalars and arrays plain numbers and lists.

    Parameters
    ----------
    obj : object
        Dicts, lists, numbers, strings, numpy values.

    Returns
    -------
    str
        The JSON text.
    """
    def clean(v):
        if isinstance(v, dict):
            return {str(k): clean(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        if isinstance(v, np.ndarray):
            return clean(v.tolist())
        if isinstance(v, (bool, np.bool_)):
            return bool(v)
        if isinstance(v, (int, np.integer)):
            return int(v)
        if isinstance(v, (float, np.floating)):
            return float(v) if np.isfinite(v) else None
        return v
    return json.dumps(clean(obj), allow_nan=False)


def _emit(out, as_json):
    print(to_json(out) if as_json else "\n".join(f"{k}: {v}" for k, v in out.items()))


def _writable_file(path, suffixes=None):
    """Check before any work that ``path`` can be written (its folder exists and is a
    writable folder, the name is not a folder, its suffix is one of ``suffixes``)."""
    p = Path(path)
    if suffixes and p.suffix.lower() not in suffixes:
        raise SystemExit2(f"{path}: the file must end in {' or '.join(suffixes)}")
    folder = p.parent if str(p.parent) else Path(".")
    if p.is_dir():
        raise OSError(21, "is a folder", str(p))
    if not folder.is_dir():
        raise OSError(2, "no such folder", str(folder))
    if not os.access(folder, os.W_OK):
        raise OSError(13, "permission denied", str(folder))


def _writable_folder(path):
    """Check before any work that ``path`` is, or can be made, a writable folder."""
    p = Path(path)
    probe = p
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise OSError(20, "not a folder", str(probe))
    if not os.access(probe, os.W_OK):
        raise OSError(13, "permission denied", str(probe))


class SystemExit2(Exception):
    """A bad flag value found after parsing: one line, exit status 2."""


def main(argv=None):
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments; None takes ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 on success; 1 when the operating system refused (a path
        that cannot be written, a full disk), with one line naming the path and the
        cause; 2 when the input or the robot is at fault; 130 when interrupted
        (Ctrl-C) and 143 on SIGTERM, after printing what was done so far.  Under
        ``--json`` an error is also one JSON object on stdout, ``error`` and ``status``.
    """
    import signal
    argv = sys.argv[1:] if argv is None else list(argv)
    as_json = "--json" in argv
    _Parser.json_errors = as_json
    _TERMINATED["seen"] = False
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        old = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:                  # not the main thread: SIGTERM keeps its handler
        old = None
    try:
        status = args.func(args)
    except (SystemExit2, BipedCourseError, ValueError, RuntimeError) as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        _error_json(exc, 2, as_json)
        return 2
    except OSError as exc:
        where = exc.filename or ""
        message = f"{where}{': ' if where else ''}{exc.strerror or exc}"
        print(f"{ap.prog}: error: {message}", file=sys.stderr)
        _error_json(message, 1, as_json)
        return 1
    except KeyboardInterrupt as exc:
        status = 143 if isinstance(exc, Terminated) else 130
        print(f"{ap.prog}: {'terminated' if status == 143 else 'interrupted'}",
              file=sys.stderr)
        _error_json("terminated" if status == 143 else "interrupted", status, as_json)
        return status
    finally:
        if old is not None:
            signal.signal(signal.SIGTERM, old)
    return 143 if status == 130 and _TERMINATED["seen"] else status


def _optimize(args):
    """The ``optimize`` command: the gait, its numbers, and full-order eigenvalues."""
    import time

    from .sim.poincare import fixed_point
    for flag, v, lo in (("--speed", args.speed, 0.0), ("--mu", args.mu, 0.0),
                        ("--u-limit", args.u_limit, 0.0)):
        if not np.isfinite(v) or v <= lo:
            raise SystemExit2(f"{flag} {v:g}: must be a positive number")
    if not np.isfinite(args.clearance) or args.clearance < 0:
        raise SystemExit2(f"--clearance {args.clearance:g}: must be >= 0")
    if args.maxiter < 1 or args.verify < 0:
        raise SystemExit2("--maxiter must be >= 1 and --verify >= 0")
    name = args.gait or {3: "walk3_hzd", 5: "rabbit5_hzd"}[args.dof]
    if gaits.spec(name).dof != args.dof:
        raise SystemExit2(f"--gait {name} is a dof-{gaits.spec(name).dof} walker, not "
                          f"dof {args.dof}")
    t0 = time.perf_counter()
    r = gaits.optimize(name, speed=args.speed, maxiter=args.maxiter, progress=args.progress,
                       limits={"mu": args.mu, "u_limit": args.u_limit,
                               "clearance": args.clearance})
    wk = gaits.build(r["gait"])
    x = np.r_[wk.gait["q0"], wk.gait["dq0"]]
    fp = fixed_point(wk.hybrid_system(), x)
    out = {"gait": r["gait"], "speed": r["speed"], "cost": r["cost"], "cot": r["cot"],
           "peak_torque": r["peak_torque"], "delta_zero_sq": r["delta_zero_sq"],
           "eigenvalues_abs": sorted(np.abs(fp.eigenvalues).tolist(), reverse=True),
           "friction_ratio_max": max(r["friction_ratio_max"], r["impact_friction"]),
           "normal_force_min": r["normal_force_min"], "clearance_min": r["clearance_min"],
           "feasible": r["feasible"], "message": r["message"],
           "iterations": r["iterations"], "limits": r["limits"]}
    if args.verify:
        res = wk.walk(args.verify, wk.gait["q0"], wk.gait["dq0"], progress=False)
        out["verify"] = {"steps": res.n_steps, "stop_reason": res.stop_reason,
                         "speed": res.speed}
    out["wall_s"] = time.perf_counter() - t0
    if not r["feasible"]:                # the gait cannot do what was asked: status 2
        from .gait.optimizer import CONSTRAINTS
        worst = int(np.argmin(r["constraints"]))
        out["error"] = (f"no feasible gait at --speed {args.speed:g}: it reached "
                        f"{r['speed']:.3f} m/s, the {CONSTRAINTS[worst]} constraint at "
                        f"{r['constraints'][worst]:+.3g}; {r['message']}")
    _emit(out, args.json)
    if "error" in out:
        print(f"python -m biped_course: error: {out['error']}", file=sys.stderr)
        return 2
    return 0


def _site(args):
    """The ``site`` command: build the site, print its index and any warnings."""
    from .site import build_site
    if args.jobs < 1:
        raise SystemExit2(f"--jobs {args.jobs}: run at least one notebook at a time")
    if not np.isfinite(args.timeout) or args.timeout <= 0:
        raise SystemExit2(f"--timeout {args.timeout:g}: must be a positive number of seconds")
    _writable_folder(args.out)
    say = None if args.quiet or args.json else (lambda line: print(line, file=sys.stderr))
    try:
        res = build_site(args.out, source=args.source, fast=args.fast, jobs=args.jobs,
                         timeout=args.timeout, allow_errors=args.allow_errors,
                         mathjax_url=args.mathjax_url, progress=say)
    except KeyboardInterrupt:              # Ctrl-C or SIGTERM: the pages built are kept
        kept = sorted(p.relative_to(args.out).as_posix() for p in Path(args.out).rglob("*.html"))
        message = f"interrupted: the {len(kept)} page(s) built so far are kept in {args.out}"
        print(f"python -m biped_course: {message}", file=sys.stderr)
        if args.json:
            print(to_json({"error": message, "status": 130, "kept": kept}))
        return 130
    out = {"index": str(Path(args.out) / "index.html"), "pages": len(res.pages),
           "files": len(res.files()), "wall_s": round(res.wall, 1),
           "execute_s": {k: round(v, 1) for k, v in res.seconds.items()},
           "warnings": res.warnings}
    if args.json:
        print(to_json(out))
    else:
        print(f"site: {out['index']} ({out['pages']} notebook pages, {out['files']} files, "
              f"{res.wall:.0f} s)")
        for w in res.warnings:
            print(f"warning: {w}")
    return 0


def _release(args):
    """The ``release`` command: student notebooks from the sources (or a staleness check)."""
    from .grading import release
    paths = release(args.source, check=args.check)
    if args.check:
        for p in paths:
            print(f"out of date: {p} (run: python -m biped_course release)")
        return 1 if paths else 0
    for p in paths:
        print(p)
    return 0


def _grade(args):
    """The ``grade`` command: one notebook's score per exercise; exit 0 whatever the score."""
    from .grading import grade_notebook
    if not np.isfinite(args.timeout) or args.timeout <= 0:
        raise SystemExit2(f"--timeout {args.timeout:g}: must be a positive number of seconds")
    out = grade_notebook(args.notebook, root=args.source, timeout=args.timeout,
                         fast=not args.full)
    if args.json:
        print(to_json(out))
    else:
        for e in out["exercises"]:
            print(f"{e['id']:>6}  {e['score']:g}/{e['max_score']:g}  {e['feedback']}")
        print(f"score {out['score']:g}/{out['max_score']:g}")
        if not out.get("confined", True):
            print("warning: the kernel ran unconfined (no Landlock on this system): the "
                  "student's code could write anything this user can; grade in a "
                  "container (docs/instructors.md)", file=sys.stderr)
    return 0


def _generate(args):
    """The ``generate`` command: a model as standalone modules, or the shipped models."""
    if args.shipped:
        from .model.loader import write_shipped
        if args.out:
            _writable_folder(args.out)
        files = [str(f) for f in write_shipped(args.out)]
    else:
        from .model.symbolic import derive
        if not args.out:
            raise SystemExit2("generate: --out FOLDER is required (or --shipped)")
        _writable_folder(args.out)
        sym = derive(args.dof, convention=args.convention, coords=args.coords)
        outputs = None
        if args.outputs != "none" and args.coords == "shape":
            try:
                outputs = OutputFamily.family(args.outputs).default(args.dof)
            except DesignError:          # the family has no outputs for this dof
                outputs = None
        files = [str(f) for f in sym.generate(args.out, cse=not args.no_cse,
                                              outputs=outputs)]
    print(to_json({"files": files}) if args.json else "\n".join(files))
    return 0


def _design(args):
    """The ``design`` command: outputs, relative degree and the LQR of a model."""
    from .control.design import design
    res = design(args.dof, args.convention, args.outputs, args.zmax, args.vmax)
    _emit(res.to_json(), args.json)
    return 0


def _walker_name(args, convention):
    """The walker that ``--gait``, ``--dof`` and ``--convention`` name together.

    Without ``--gait``, the default walker of the dof (3) and convention (physical);
    with it, any ``--dof`` or ``--convention`` given must be the gait's own."""
    if args.gait is None:
        return gaits.default_walker(args.dof or 3, convention or "physical")
    s = gaits.spec(args.gait)
    for flag, given, own in (("--dof", args.dof, s.dof), ("--convention", convention,
                                                           s.convention)):
        if given is not None and given != own:
            raise SystemExit2(f"--gait {args.gait} is a {flag.strip('-')} {own} walker, "
                              f"not {flag} {given}: give one of the two")
    return args.gait


def _walk(args):
    """The ``walk`` command: a walk's summary (130 when interrupted), a figure if asked."""
    from .course.plots import save_walk
    if args.steps < 1:
        raise SystemExit2(f"--steps {args.steps}: walk at least one step")
    if args.save:
        _writable_file(args.save, (".png", ".gif"))
    wk = gaits.build(_walker_name(args, args.convention))
    res = wk.walk(args.steps, wk.gait["q0"], wk.gait["dq0"], tstep=args.tstep,
                  Ts=args.Ts, method=args.method, rtol=args.rtol, atol=args.atol,
                  progress=False, keep_every=args.keep_every)
    out = res.summary()
    out["gait"] = wk.name
    status = 130 if res.outcome.reason is StopReason.INTERRUPTED else 0
    if args.save and len(res.t) and status == 0:   # an interrupted walk is not drawn
        import matplotlib
        matplotlib.use("Agg")
        try:
            out["saved"] = str(save_walk(res, args.save))
        except KeyboardInterrupt:                   # the save stops; the walk is printed
            out["saved"], status = None, 130
            out["error"] = f"interrupted while saving {args.save}: nothing was saved"
        except OSError as exc:
            out["saved"], status = None, 1
            out["error"] = f"{exc.filename}: {exc.strerror or exc}"
    _emit(out, args.json)
    if "error" in out:
        print(f"python -m biped_course: error: {out['error']}", file=sys.stderr)
    return 143 if status == 130 and _TERMINATED["seen"] else status


def _limit_cycle(args):
    """The ``limit-cycle`` command: the fixed point and eigenvalues after a warm-up walk."""
    from .sim.poincare import fixed_point
    wk = gaits.build(_walker_name(args, None))
    res = wk.walk(args.warmup, wk.gait["q0"], wk.gait["dq0"], progress=False)
    if res.n_steps < args.warmup:
        raise SystemExit2(f"the gait did not walk {args.warmup} steps: {res.stop_reason}")
    fp = fixed_point(wk.hybrid_system(), res.x_final)
    out = {"gait": wk.name, "fixed_point": fp.x.tolist(),
           "eigenvalues": [[float(e.real), float(e.imag)] for e in fp.eigenvalues],
           "eigenvalues_abs": np.abs(fp.eigenvalues).tolist(),
           "period": fp.period, "speed": fp.speed, "fd_step": fp.step,
           "newton_iterations": fp.iterations, "residual": fp.residual}
    _emit(out, args.json)
    return 0


def _cache(args):
    """The ``cache`` command: what the model cache holds, or empty it."""
    from .model import cache
    from .sim.kernel import kernel_code
    if args.clear:
        out = {"root": str(cache.cache_root()), "removed": cache.clear_cache()}
    else:
        out = cache.cache_info({"kernels": kernel_code()})
    if args.json:
        print(to_json(out))
    elif args.clear:
        print(f"removed {out['removed']} cache folder(s) under {out['root']}")
    else:
        print(f"cache: {out['root']} (current code {out['code']})")
        for e in out["entries"]:
            print(f"  {e['code']}/{e['model']}: {e['files']} files, "
                  f"{e['bytes'] / 1024:.0f} kB{'' if e['current'] else ' (old code)'}")
    return 0


def _bench(args):
    """The ``bench`` command: every benchmark with its baseline, timed in the same run."""
    from . import bench
    res = bench.run(args.only)
    print(to_json(res) if args.json else bench.table(res))
    return 0

"""Command line: ``python -m biped_course {generate,design,bench} ...``.

Every command can print JSON (``--json``); bad flags get a one-line error and exit
code 2.
"""
from __future__ import annotations

import argparse
import json
import sys


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _model_args(p, dofs=None):
    p.add_argument("--dof", type=int, default=3, choices=dofs)
    p.add_argument("--convention", default="physical", choices=["physical", "thesis"])
    p.add_argument("--coords", default="shape", choices=["shape", "relative"])


def build_parser():
    ap = _Parser(prog="python -m biped_course",
                 description="biped_course: models, controllers and walks of planar bipeds")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    g = sub.add_parser("generate", help="write a model as standalone modules (thesis 3.2)")
    _model_args(g)
    g.add_argument("--out", required=True, help="output folder")
    g.add_argument("--no-cse", action="store_true", help="write expressions in full")
    g.add_argument("--json", action="store_true")

    d = sub.add_parser("design", help="outputs, relative degree and LQR (thesis 2.6-2.8)")
    d.add_argument("--dof", type=int, default=3, choices=[3, 5])
    d.add_argument("--convention", default="physical", choices=["physical", "thesis"])
    d.add_argument("--outputs", default="thesis", choices=["thesis", "bezier"])
    d.add_argument("--zmax", type=float, nargs="+", help="z_max, (2.131); default (2.133)")
    d.add_argument("--vmax", type=float, nargs="+", help="v_max, (2.131); default (2.133)")
    d.add_argument("--json", action="store_true")

    b = sub.add_parser("bench", help="benchmarks, as ratios to baselines timed alongside")
    b.add_argument("--json", action="store_true")
    b.add_argument("--only", nargs="*", help="names of benchmarks to run")
    return ap


def main(argv=None):
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        if args.command == "generate":
            from .model import derive
            sym = derive(args.dof, convention=args.convention, coords=args.coords)
            files = [str(f) for f in sym.generate(args.out, cse=not args.no_cse)]
            print(json.dumps({"files": files}) if args.json else "\n".join(files))
        elif args.command == "design":
            from .design import design
            res = design(args.dof, args.convention, args.outputs, args.zmax, args.vmax)
            out = res.to_json()
            if args.json:
                print(json.dumps(out))
            else:
                for k, v in out.items():
                    print(f"{k}: {v}")
        elif args.command == "bench":
            from . import bench
            bench.main(as_json=args.json, names=args.only)
    except ValueError as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``hybrid-rrt generate``: write a design's Verilog and a JSON manifest."""

import json
import os

from ..design import manifest
from ..sim import emit_verilog
from .common import OUTPUT_FOLDER, print_json, progress
from .design_args import add_design_args, design_from_args


def register(sub):
    p = sub.add_parser("generate", help="write Verilog and a manifest of a design")
    add_design_args(p)
    p.add_argument(
        "--out",
        required=True,
        type=OUTPUT_FOLDER,
        metavar="DIR",
        help="output folder (created if missing; must not be a file)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    sc, m, comb, comp, name, plan = design_from_args(args)
    with progress(f"writing the Verilog of {name}"):
        text = emit_verilog(comp, name)
    os.makedirs(args.out, exist_ok=True)
    vpath = os.path.join(args.out, f"{name}.v")
    mpath = os.path.join(args.out, f"{name}.json")
    with open(vpath, "w") as f:
        f.write(text)
    info = manifest(
        comp,
        name,
        plan,
        args.arch,
        sc,
        m=m,
        unroll=args.unroll,
        cordic_share=args.cordic_share,
        collision_share=args.collision_share,
        combinatorial_cores=list(comb) if comb is not None else None,
        verilog=os.path.basename(vpath),
    )
    with open(mpath, "w") as f:
        json.dump(info, f, indent=1)
    summary = {
        "verilog": vpath,
        "manifest": mpath,
        "top": name,
        "arch": args.arch,
        "n": args.n,
        "m": m,
        "ports": len(info["ports"]),
        "verilog_lines": text.count("\n"),
    }
    if args.json:
        print_json(summary)
    else:
        print(f"{name}: {vpath} ({summary['verilog_lines']} lines), manifest {mpath}")
    return 0

"""``hybrid-rrt build zedboard``: write the ZedBoard's complete Vivado build tree.

With no design options it builds the README's main job (4 cores on Map 1, differential drive,
1000 nodes, seed 1) as a hybrid with M = 1, which fits the xc7z020 with room to spare.
``--run`` runs Vivado on the tree when ``vivado`` is on PATH (exit 2 otherwise).
See :mod:`hybrid_rrt.zedboard` and docs/zedboard.md.
"""

import os

from . import CliError
from .common import OUTPUT_FOLDER, print_json, progress
from .design_args import add_design_args, resolve_hybrid, scenario_from

BOARDS = ("zedboard",)


def _address(text):
    """A 4 KiB-aligned address in M_AXI_GP0's range (the design checks the slave's aperture
    alignment when it is built)."""
    import argparse

    try:
        v = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected an address such as 0x43C00000, not {text!r}"
        ) from None
    if not 0x4000_0000 <= v <= 0x7FFF_FFFF or v & 0xFFF:
        raise argparse.ArgumentTypeError(
            f"expected a 4 KiB-aligned address in M_AXI_GP0's "
            f"range 0x40000000 to 0x7FFFFFFF, not {text!r}"
        )
    return v


_address.__name__ = "address"


def register(sub):
    p = sub.add_parser(
        "build",
        help="write a board's Vivado build tree (Verilog, XDC, Tcl)",
        description="Write the complete Vivado build tree of a board design: "
        "the accelerator with its AXI4-Lite slave, the top level "
        "with the Zynq PS block design, pins, project script, "
        "build.sh, a C header and a manifest. Vivado is only needed "
        "to run it (--run).",
    )
    p.add_argument("board", choices=BOARDS, help="target board")
    add_design_args(p, default_arch="hybrid", default_n=4)
    p.set_defaults(nodes=1000)
    for a in p._actions:  # a hybrid's M defaults to 1 here (see run)
        if a.dest == "m":
            a.help += " (default for the Zedboard: 1)"
    p.add_argument(
        "--base-address",
        type=_address,
        default=0x43C00000,
        help="the slave's address on M_AXI_GP0 (default: 0x43C00000)",
    )
    p.add_argument(
        "--vadj",
        choices=("1.8", "2.5", "3.3"),
        default="1.8",
        help="ZedBoard J18 (VADJ) setting, the button's I/O standard (default: %(default)s)",
    )
    p.add_argument(
        "--out",
        type=OUTPUT_FOLDER,
        default="zedboard-build",
        metavar="DIR",
        help="output folder, created if missing (default: %(default)s)",
    )
    p.add_argument("--run", action="store_true", help="run Vivado on the tree (needs vivado)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args):
    from ..zedboard import ZedboardDesign, check_vivado, run_vivado, write_tree

    if args.arch == "core":
        raise CliError(
            "--arch core is one core without a roadmap; the Zedboard build needs "
            "a system: hierarchical, combinatorial or hybrid"
        )
    if args.arch == "hybrid" and args.m is None:
        args.m = "1"
    sc = scenario_from(args)
    m, comb = resolve_hybrid(args, sc.plan())
    design = ZedboardDesign(
        scenario=sc,
        arch=args.arch,
        m=m if m is not None else 0,
        comb_cores=comb,
        unroll=args.unroll,
        cordic_share=args.cordic_share,
        base_address=args.base_address,
        vadj=args.vadj,
    )
    design.accelerator()  # the slave's aperture: the base address must be aligned
    if args.run:
        check_vivado()
    with progress(f"writing the Zedboard build tree of {design.summary()}"):
        paths = write_tree(design, args.out)
    out = {
        "board": args.board,
        "out": args.out,
        "design": design.summary(),
        "arch": args.arch,
        "n": sc.n,
        "m": m,
        "combinatorial_cores": list(comb) if comb is not None else None,
        "base_address": f"0x{design.base_address:08X}",
        "files": [os.path.basename(p) for p in paths],
        "vivado": None,
    }
    if args.run:
        with progress("running Vivado (this takes tens of minutes)"):
            code = run_vivado(args.out)
        out["vivado"] = code
    if args.json:
        print_json(out)
    else:
        print(f"ZedBoard build tree of {design.summary()} in {args.out}: {', '.join(out['files'])}")
        if args.run:
            print(f"vivado exited with {out['vivado']}")
        else:
            print(f"build it with {os.path.join(args.out, 'build.sh')} (needs Vivado)")
    if args.run and out["vivado"] != 0:
        return 1
    return 0

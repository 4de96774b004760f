"""``hybrid-rrt build zedboard``: write the ZedBoard's complete Vivado build tree.

With no design options it builds the README's main job (16 cores on Map 1, differential drive,
10,000 nodes, seed 1) as a hybrid at the planner's M (16), the largest of the paper's systems
that fits the xc7z020 with the AXI4-Lite slave (Yosys: hdl/zedboard/resources.json).
``--resources`` adds that report (Yosys per block, minutes; cached) to the tree.
``--run`` runs Vivado on the tree when ``vivado`` is on PATH (exit 2 otherwise).
See :mod:`hybrid_rrt.zedboard` and docs/zedboard.md.
"""

import json
import os

from ..zedboard.tree import DEFAULT_M, DEFAULT_SCENARIO, RESOURCES_FILE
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
    add_design_args(p, default_arch="hybrid", default_n=DEFAULT_SCENARIO.n)
    p.set_defaults(nodes=DEFAULT_SCENARIO.nodes)
    for a in p._actions:  # a hybrid's M defaults to the planner's here (see run)
        if a.dest == "m":
            a.help += f" (default for the Zedboard: {DEFAULT_M})"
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
    p.add_argument(
        "--resources",
        action="store_true",
        help="also synthesise the accelerator with Yosys, per block (minutes; cached), and "
        "write its figures and whether it fits to resources.json in the tree",
    )
    p.add_argument("--run", action="store_true", help="run Vivado on the tree (needs vivado)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def resources_json(design, files):
    """resources.json of the tree: :func:`hybrid_rrt.cli.resources.report` of the
    accelerator synthesised per block (:func:`hybrid_rrt.synth.synthesize_system`), with the
    SHA-256 of the tree's rrt_axi.v it measured."""
    import hashlib

    from ..synth import synthesize_system
    from ..zedboard.top import ACCELERATOR_NAME
    from .resources import report

    acc = design.accelerator()
    system = synthesize_system(acc, progress=progress)
    sc = design.scenario
    m = len(acc.comb_cores) if design.arch == "hybrid" else None
    out = report(design.arch, sc.n, m, acc.plan, system.total, system)
    verilog = files[f"{ACCELERATOR_NAME}.v"]
    out["design"] = design.summary()
    out["verilog"] = f"{ACCELERATOR_NAME}.v"
    out["verilog_sha256"] = hashlib.sha256(verilog.encode()).hexdigest()
    return json.dumps(out, indent=1) + "\n"


def run(args):
    from ..zedboard import ZedboardDesign, build_files, check_vivado, run_vivado, write_files

    if args.arch == "core":
        raise CliError(
            "--arch core is one core without a roadmap; the Zedboard build needs "
            "a system: hierarchical, combinatorial or hybrid"
        )
    if args.search != "auto":
        raise CliError(
            "--search is auto in the Zedboard build (its cores search by their tree size)"
        )
    if args.arch == "hybrid" and args.m is None:
        args.m = DEFAULT_M
    sc = scenario_from(args)
    m, comb = resolve_hybrid(args, sc.plan())
    design = ZedboardDesign(
        scenario=sc,
        arch=args.arch,
        m=m if m is not None else 0,
        comb_cores=comb,
        unroll=args.unroll,
        cordic_share=args.cordic_share,
        collision_share=args.collision_share,
        base_address=args.base_address,
        vadj=args.vadj,
    )
    design.check_address()  # the slave's aperture: the base address must be aligned
    if args.run:
        check_vivado()
    with progress(f"generating the Zedboard build tree of {design.summary()}"):
        files = build_files(design)
    if args.resources:
        files[RESOURCES_FILE[0]] = resources_json(design, files)
    with progress(f"writing it to {args.out}"):
        paths = write_files(files, args.out)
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
        "resources": json.loads(files[RESOURCES_FILE[0]]) if args.resources else None,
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
        if args.resources:
            r = out["resources"]
            print(
                f"Yosys, per block: {r['lut']} LUT ({100 * r['utilisation']['lut']:.1f}%), "
                f"{r['ff']} FF, {r['dsp']} DSP48E1, {r['bram18']} RAMB18 + {r['bram36']} "
                f"RAMB36, longest path {r['logic_levels']} cells; fits xc7z020: "
                f"{'yes' if r['fits_xc7z020'] else 'NO'}"
            )
        if args.run:
            print(f"vivado exited with {out['vivado']}")
        else:
            print(f"build it with {os.path.join(args.out, 'build.sh')} (needs Vivado)")
    if args.run and out["vivado"] != 0:
        return 1
    return 0

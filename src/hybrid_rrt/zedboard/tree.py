"""The ZedBoard build tree: every file Vivado needs, generated without Vivado."""

import json
import os
import shutil
import subprocess
from dataclasses import dataclass, field

from ..checks import check_int
from ..gateware.axi import RrtAxiLite
from ..gateware.cordic import DEFAULT_UNROLL
from ..gateware.collision_port import DEFAULT_COLLISION_SHARE
from ..gateware.system import ARCHS
from ..gateware.unused import mark_used
from ..scenario import Scenario
from .platform import ps_platform
from .software import c_header, c_sources, readme
from .top import ACCELERATOR_NAME, TOP_NAME, ZedboardTop
from .vivado import build_sh, build_tcl, system_bd_tcl

__all__ = [
    "ZedboardDesign",
    "default_design",
    "build_files",
    "write_tree",
    "check_vivado",
    "run_vivado",
    "VivadoMissing",
    "DEFAULT_BASE_ADDRESS",
    "DEFAULT_SCENARIO",
    "TREE_FILES",
    "RESOURCES_FILE",
    "write_files",
]

#: Where Vivado's address editor puts the first PL peripheral on M_AXI_GP0.
DEFAULT_BASE_ADDRESS = 0x43C0_0000
#: The README's main job: 16 cores on Map 1, differential drive, 10,000 nodes, seed 1. With
#: the planner's M (16) and the AXI4-Lite slave it is the largest of the paper's systems
#: (N = 4, 16, 32, 64) that fits the xc7z020 by Yosys' count: hdl/zedboard/resources.json.
DEFAULT_SCENARIO = Scenario(map="map1", kinematics="differential", n=16, seed=1, nodes=10000)
#: The default design's M: the planner's, under its default power budget.
DEFAULT_M = "auto"

#: The tree's files, in order, and what each is.
TREE_FILES = (
    ("README.md", "this file"),
    (
        f"{ACCELERATOR_NAME}.v",
        "the accelerator: RRT cores, write network, roadmap, AXI4-Lite slave (Amaranth)",
    ),
    (f"{TOP_NAME}.v", "the top level: block design wrapper, accelerator, LEDs, button (Amaranth)"),
    (f"{TOP_NAME}.xdc", "pins and the GCLK clock, from boards/zedboard.py (Amaranth)"),
    ("system_bd.tcl", "the Zynq PS block design (processing_system7, interconnect, reset)"),
    ("build.tcl", "the Vivado project: sources, block design, synthesis to bitstream and XSA"),
    ("build.sh", "runs build.tcl in Vivado's batch mode"),
    (
        f"{ACCELERATOR_NAME}.h",
        "register offsets, design constants and the built-in configuration for C on the PS",
    ),
    (
        "rrt_driver.h",
        "a small bare-metal C driver: its API and the register access it uses "
        "(generic: all from rrt_axi.h)",
    ),
    ("rrt_driver.c", "the driver"),
    (
        "rrt_example.c",
        "a bare-metal example: configure, start, wait for the interrupt, read "
        "the cycles and the roadmap",
    ),
    (
        f"{ACCELERATOR_NAME}.json",
        "manifest: parameters, ports, layouts, register map, built-in configuration",
    ),
)


#: Written only by ``hybrid-rrt build zedboard --resources`` (Yosys, minutes), so not one of
#: :func:`build_files`; ``verilog_sha256`` in it says which rrt_axi.v it measured.
RESOURCES_FILE = (
    "resources.json",
    "Yosys synth_xilinx figures of the accelerator per block (cores, CORDICs, write network, "
    "map memories, AXI slave) and whether it fits; only with --resources",
)


class VivadoMissing(ValueError):
    """``--run`` without Vivado on PATH."""


@dataclass(frozen=True)
class ZedboardDesign:
    """What the ZedBoard build is made of.

    ``scenario`` fixes the cores (its ``nodes`` is TARGET's reset value and sizes the trees);
    ``arch``/``m``/``comb_cores`` the write network (``comb_cores`` default:
    :func:`hybrid_rrt.planning.combinatorial_cores`, as every other design); ``base_address``
    the slave's address on M_AXI_GP0 (aligned to its aperture); ``vadj`` the J18 setting (the
    button's bank).
    """

    scenario: Scenario = field(default_factory=lambda: DEFAULT_SCENARIO)
    arch: str = "hybrid"
    m: int = 1
    comb_cores: tuple | None = None
    unroll: int = DEFAULT_UNROLL
    cordic_share: int | None = None
    collision_share: int = DEFAULT_COLLISION_SHARE
    base_address: int = DEFAULT_BASE_ADDRESS
    vadj: str = "1.8"

    def __post_init__(self):
        if not isinstance(self.scenario, Scenario):
            raise TypeError(f"Scenario must be a Scenario, not {self.scenario!r}")
        if self.arch not in ARCHS:
            raise ValueError(
                f"The Zedboard design needs a system: "
                f"{', '.join(ARCHS[:-1])} or {ARCHS[-1]}, not {self.arch!r}"
            )
        if not 1 <= self.scenario.nodes <= 65535:
            raise ValueError(
                f"Nodes must be from 1 to 65535 (the TARGET register), not {self.scenario.nodes!r}"
            )
        b = check_int(self.base_address, "Base address")
        if not 0x4000_0000 <= b <= 0x7FFF_FFFF or b & 0xFFF:
            raise ValueError(
                f"Base address must be a 4 KiB-aligned address in M_AXI_GP0's "
                f"range 0x40000000 to 0x7FFFFFFF, not {b!r}"
            )

    def plan(self):
        return self.scenario.plan()

    def summary(self):
        sc = self.scenario
        m = f", M={self.m}" if self.arch == "hybrid" else ""
        return f"{self.arch} N={sc.n}{m}, {sc.kinematics} on {sc.map}, {sc.nodes} nodes"

    def accelerator(self, plan=None):
        """The :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` (checks the address alignment)."""
        plan = plan or self.plan()
        m = self.m if self.arch == "hybrid" else None
        acc = RrtAxiLite(
            plan,
            arch=self.arch,
            m=m,
            comb_cores=self.comb_cores if m is not None else None,
            unroll=self.unroll,
            target=self.scenario.nodes,
            map_load=True,
            cordic_share=self.cordic_share,
            collision_share=self.collision_share,
        )
        if self.base_address % acc.regs.aperture:
            mark_used(acc)  # built only to be checked: no "never used" warning with the error
            raise ValueError(
                f"Base address {self.base_address:#010x} is not aligned to the "
                f"slave's {acc.regs.aperture:#x}-byte aperture"
            )
        return acc

    def check_address(self, plan=None):
        """Check that the base address is aligned to the slave's aperture (ValueError), before
        any work; the accelerator built for it is not elaborated and does not warn."""
        mark_used(self.accelerator(plan))


def default_design():
    """The default ZedBoard design (``hybrid-rrt build zedboard`` with no options): the
    README's main job, 16 cores on Map 1 (differential drive, 10,000 nodes, seed 1), hybrid
    at the planner's M under its default power budget, the cores the BFS-area tagging picks
    combinatorial."""
    from ..planning import DEFAULT_POWER_BUDGET, combinatorial_cores, resolve_m

    sc = DEFAULT_SCENARIO
    m = resolve_m(sc.n, DEFAULT_M, DEFAULT_POWER_BUDGET)
    return ZedboardDesign(scenario=sc, m=m, comb_cores=combinatorial_cores(sc.plan(), m))


def build_files(design):
    """``{file name: text}`` of the build tree of ``design`` (deterministic, no Vivado)."""
    from amaranth.back import verilog

    from .. import design as design_mod

    plan = design.plan()
    acc = design.accelerator(plan)
    regs = acc.regs
    files = {}
    accel_v = verilog.convert(acc, name=ACCELERATOR_NAME, emit_src=False)
    platform = ps_platform(vadj=design.vadj)
    note = (
        "# FCLK_CLK0 (the accelerator's clock) is constrained by the processing_system7 IP "
        "from\n# PCW_FPGA0_PERIPHERAL_FREQMHZ; the PS's DDR and MIO pins are placed by it "
        "too.\n"
    )
    bplan = platform.build(
        ZedboardTop(regs.addr_bits),
        name=TOP_NAME,
        do_build=False,
        emit_src=False,
        add_constraints=note,
    )
    sources = [f"{ACCELERATOR_NAME}.v", f"{TOP_NAME}.v"]
    manifest = design_mod.manifest(
        acc,
        ACCELERATOR_NAME,
        plan,
        design.arch,
        design.scenario,
        board="zedboard",
        part=platform.part,
        top=TOP_NAME,
        m=len(acc.comb_cores),
        combinatorial_cores=list(acc.comb_cores),
        unroll=design.unroll,
        cordic_share=acc.system.cordic_share,
        collision_share=design.collision_share,
        target_reset=acc.target,
        base_address=design.base_address,
        aperture=regs.aperture,
        design_registers=acc.info_words(),
        register_map=regs.as_dict(),
        register_table=regs.rows(),
        files=[name for name, _ in TREE_FILES],
    )
    manifest["design"] = design.arch
    manifest["top"] = TOP_NAME
    manifest["accelerator"] = ACCELERATOR_NAME
    files["README.md"] = readme(design, acc, (*TREE_FILES, RESOURCES_FILE))
    files[f"{ACCELERATOR_NAME}.v"] = accel_v
    files[f"{TOP_NAME}.v"] = bplan.files[f"{TOP_NAME}.v"]
    files[f"{TOP_NAME}.xdc"] = bplan.files[f"{TOP_NAME}.xdc"]
    files["system_bd.tcl"] = system_bd_tcl(base_address=design.base_address, aperture=regs.aperture)
    files["build.tcl"] = build_tcl(
        part=platform.part, top=TOP_NAME, sources=sources, constraints=[f"{TOP_NAME}.xdc"]
    )
    files["build.sh"] = build_sh()
    files[f"{ACCELERATOR_NAME}.h"] = c_header(design, acc)
    files.update(c_sources())
    files[f"{ACCELERATOR_NAME}.json"] = json.dumps(manifest, indent=1) + "\n"
    assert list(files) == [name for name, _ in TREE_FILES]
    return files


def write_tree(design, out):
    """Write the build tree of ``design`` into folder ``out``; returns the paths written."""
    return write_files(build_files(design), out)


def write_files(files, out):
    """Write ``{file name: text}`` (:func:`build_files`, perhaps with :data:`RESOURCES_FILE`)
    into folder ``out``, build.sh executable; returns the paths written."""
    os.makedirs(out, exist_ok=True)
    paths = []
    for name, text in files.items():
        path = os.path.join(out, name)
        with open(path, "w", newline="\n") as f:
            f.write(text)
        if name.endswith(".sh"):
            os.chmod(path, 0o755)
        paths.append(path)
    return paths


def check_vivado():
    """The path of ``vivado``; :class:`VivadoMissing` when it is not on PATH."""
    exe = shutil.which("vivado")
    if exe is None:
        raise VivadoMissing(
            "--run needs Vivado, and vivado is not on PATH: build the tree "
            "without --run and run its build.sh where Vivado is installed"
        )
    return exe


def run_vivado(out):
    """Run ``build.tcl`` of the tree in ``out`` with Vivado; returns Vivado's exit code.
    Raises :class:`VivadoMissing` when ``vivado`` is not on PATH."""
    exe = check_vivado()
    return subprocess.call(
        [exe, "-mode", "batch", "-nojournal", "-log", "vivado.log", "-source", "build.tcl"], cwd=out
    )

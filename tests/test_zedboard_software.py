"""The PS side of the ZedBoard build tree: the C driver (rrt_driver.h, rrt_driver.c) and the
bare-metal example (rrt_example.c).

* They are in every tree, byte for byte the package's copies, and take every offset from the
  generated rrt_axi.h (no numbers of their own); the header's new tables (RRT_CFG_OFFSETS,
  RRT_RM_STATE_OFFSETS, RRT_BUILTIN_CONFIG) are compiled and checked against the register map
  and the plan.
* They compile for the Zynq's Cortex-A9 with ``arm-none-eabi-gcc`` (:data:`ARM_CFLAGS`:
  freestanding, no C library, every warning an error) for three designs, and the example links
  (``-nostdlib -nostartfiles`` with a two-line ``_start``) with no undefined symbol, so it needs
  nothing from a C library (no memcpy/memset emitted). A missing compiler fails under CI and
  skips elsewhere.
* The same C, compiled for the host with its register accesses redirected to callbacks
  (:func:`hybrid_rrt.sim.tb_driver.build_host_library`), runs in a cocotb test against the
  tree's own rrt_axi.v in Verilator through cocotbext-axi (:mod:`hybrid_rrt.sim.tb_driver`): the
  example's ``main`` configures, starts, waits for the interrupt and reads the cycles and the
  roadmap, which must equal the golden model; SLVERR reaches the C as ``RRT_ERR_BUS``.
"""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from hybrid_rrt import sim
from hybrid_rrt.gateware.axi import CFG_BASE
from hybrid_rrt.gateware.core import config_value
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.tb_driver import build_host_library
from hybrid_rrt.zedboard import TREE_FILES, ZedboardDesign, default_design, write_tree
from hybrid_rrt.zedboard.software import C_SOURCES, c_header, c_sources

HDL = Path(__file__).resolve().parents[1] / "hdl" / "zedboard"

#: How CI compiles the tree's C for the PS (objects; the link adds -nostartfiles).
ARM_CFLAGS = [
    "-mcpu=cortex-a9",
    "-ffreestanding",
    "-nostdlib",
    "-std=c99",
    "-pedantic",
    "-O2",
    "-Wall",
    "-Wextra",
    "-Werror",
    "-Wshadow",
    "-Wconversion",
    "-Wstrict-prototypes",
    "-Wmissing-prototypes",
]
#: A trivial entry for the link check (no stack or .bss setup: the ELF is linked, never run).
ENTRY_C = (
    "int main(void);\nvoid _start(void);\n\nvoid _start(void)\n{\n    main();\n"
    "    for (;;)\n        ;\n}\n"
)

#: Other designs the generic driver must compile for (header only: no Verilog needed).
OTHER_DESIGNS = {
    "quadcopter-hierarchical": ZedboardDesign(
        scenario=Scenario(map="map1", kinematics="quadcopter", n=3, seed=2, nodes=100, capacity=64),
        arch="hierarchical",
    ),
    "fixedwing-combinatorial": ZedboardDesign(
        scenario=Scenario(map="map1", kinematics="fixedwing", n=2, seed=4, nodes=50, capacity=32),
        arch="combinatorial",
    ),
}

#: The cocotb design: 4 cores of 64 nodes (a 256-record roadmap), hybrid M = 1, TARGET resets
#: to 200; the example is compiled to write TARGET = 150.
COCOTB_SCENARIO = Scenario(
    map="map1", kinematics="differential", n=4, seed=3, nodes=200, capacity=64
)
COCOTB_TARGET = 150


def _arm_tools():
    """arm-none-eabi-gcc, -nm and -readelf (binutils-arm-none-eabi, a dependency of
    gcc-arm-none-eabi)."""
    tools = [shutil.which(f"arm-none-eabi-{t}") for t in ("gcc", "nm", "readelf")]
    if None in tools:
        sim.unavailable(
            "arm-none-eabi-gcc",
            "arm-none-eabi-gcc, -nm or -readelf is not on PATH (apt-get install gcc-arm-none-eabi)",
        )
    return tools


def _host_cc():
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        sim.unavailable("a C compiler", "neither gcc nor cc is on PATH")
    return cc


def _write_c_tree(design, folder):
    """rrt_axi.h of ``design`` and the C sources, as the tree has them (no Verilog)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "rrt_axi.h").write_text(c_header(design, design.accelerator()))
    for name, text in c_sources().items():
        (folder / name).write_text(text)
    return folder


def test_c_sources_in_the_tree():
    names = [name for name, _ in TREE_FILES]
    assert [n for n in names if n.endswith((".c", ".h"))] == ["rrt_axi.h", *C_SOURCES]
    for name, text in c_sources().items():
        assert (HDL / name).read_text() == text, f"hdl/zedboard/{name} is not the package's"
        assert text.endswith("\n")
    # one source of truth: the driver has no numbers of its own, the example one (its seed XOR)
    src = c_sources()
    for name in ("rrt_driver.h", "rrt_driver.c"):
        assert re.findall(r"\b0x[0-9A-Fa-f]+", src[name]) == [], name
        assert re.findall(r"\b(?:[1-9]\d*)u\b", src[name]) == [], name
    assert re.findall(r"\b0x[0-9A-Fa-f]+", src["rrt_example.c"]) == ["0x5EED"] * 2
    assert "RRT_BUILTIN_CONFIG" in src["rrt_example.c"]
    readme = (HDL / "README.md").read_text()
    for name in C_SOURCES:
        assert f"`{name}`" in readme


def test_header_tables(tmp_path):
    """RRT_CFG_OFFSETS, RRT_RM_STATE_OFFSETS and RRT_BUILTIN_CONFIG of hdl/zedboard/rrt_axi.h,
    compiled and printed, against the default design's register map and plan."""
    cc = _host_cc()
    design = default_design()
    acc = design.accelerator()
    regs = acc.regs
    prog = """\
#include <stdint.h>
#include <stdio.h>
#include "rrt_axi.h"
static const uint32_t cfg[] = RRT_CFG_OFFSETS;
static const uint32_t state[] = RRT_RM_STATE_OFFSETS;
static const uint32_t builtin[RRT_N_CORES][RRT_CFG_WORDS] = RRT_BUILTIN_CONFIG;
int main(void)
{
    unsigned k, j;
    printf("%u %u\\n", (unsigned)(sizeof cfg / sizeof cfg[0]), (unsigned)RRT_CFG_WORDS);
    printf("%u %u\\n", (unsigned)(sizeof state / sizeof state[0]), (unsigned)RRT_RM_STATE_WORDS);
    for (j = 0; j < RRT_CFG_WORDS; j++)
        printf("%u ", (unsigned)cfg[j]);
    printf("\\n");
    for (j = 0; j < RRT_RM_STATE_WORDS; j++)
        printf("%u ", (unsigned)state[j]);
    printf("\\n");
    for (k = 0; k < RRT_N_CORES; k++) {
        for (j = 0; j < RRT_CFG_WORDS; j++)
            printf("%lu ", (unsigned long)builtin[k][j]);
        printf("\\n");
    }
    return 0;
}
"""
    (tmp_path / "t.c").write_text(prog)
    subprocess.run(
        [
            cc,
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-I",
            str(HDL),
            "-o",
            str(tmp_path / "t"),
            str(tmp_path / "t.c"),
        ],
        check=True,
    )
    out = subprocess.run(
        [str(tmp_path / "t")], check=True, capture_output=True, text=True
    ).stdout.splitlines()
    n_cfg, n_state = len(regs.config_fields), len(regs.record_fields) - 3
    assert out[0] == f"{n_cfg} {n_cfg}" and out[1] == f"{n_state} {n_state}"
    assert [int(v) for v in out[2].split()] == [
        regs.config_address(0, f["name"]) - CFG_BASE for f in regs.config_fields
    ]
    assert [int(v) for v in out[3].split()] == [
        regs.record_address(0, f["name"]) - regs.rm_base for f in regs.record_fields[3:]
    ]
    assert [[int(v) for v in line.split()] for line in out[4:]] == [
        regs.config_words(config_value(c)) for c in acc.plan.configs
    ]


@pytest.mark.parametrize("which", ["default", *OTHER_DESIGNS])
def test_arm_build(which, tmp_path):
    """Objects of rrt_driver.c and rrt_example.c for the Cortex-A9, and the example linked."""
    gcc, nm, readelf = _arm_tools()
    tree = HDL if which == "default" else _write_c_tree(OTHER_DESIGNS[which], tmp_path / "c")
    (tmp_path / "entry.c").write_text(ENTRY_C)
    objects = []
    for src in (tree / "rrt_driver.c", tree / "rrt_example.c", tmp_path / "entry.c"):
        obj = tmp_path / (src.stem + ".o")
        res = subprocess.run(
            [gcc, *ARM_CFLAGS, "-I", str(tree), "-c", str(src), "-o", str(obj)],
            capture_output=True,
            text=True,
        )
        assert res.returncode == 0 and not res.stderr, f"{src.name}:\n{res.stderr}"
        objects.append(str(obj))
    elf = tmp_path / "rrt_example.elf"
    res = subprocess.run(
        [gcc, *ARM_CFLAGS, "-nostartfiles", *objects, "-o", str(elf)],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0 and not res.stderr, res.stderr
    undefined = subprocess.run(
        [nm, "-u", str(elf)], check=True, capture_output=True, text=True
    ).stdout
    assert undefined == "", f"the example needs symbols nothing defines:\n{undefined}"
    defined = subprocess.run(
        [nm, "--defined-only", str(elf)], check=True, capture_output=True, text=True
    ).stdout
    symbols = {line.split()[-1] for line in defined.splitlines()}
    assert {
        "_start",
        "main",
        "rrt_example",
        "rrt_example_result",
        "rrt_example_roadmap",
        "rrt_probe",
        "rrt_configure_core",
        "rrt_wait_done",
        "rrt_read_roadmap",
    } <= symbols
    head = subprocess.run(
        [readelf, "-h", str(elf)], check=True, capture_output=True, text=True
    ).stdout
    assert re.search(r"Class:\s+ELF32", head) and re.search(r"Machine:\s+ARM", head), head


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_driver_and_example_in_cocotb(simulator, tmp_path):
    """The example's main and the driver, compiled for the host, driving the tree's rrt_axi.v in
    Verilator and in Icarus through cocotbext-axi (hybrid_rrt.sim.tb_driver)."""
    sim.require(simulator)
    cc = _host_cc()
    design = ZedboardDesign(scenario=COCOTB_SCENARIO, arch="hybrid", m=1)
    tree = tmp_path / "tree"
    write_tree(design, tree)
    acc = design.accelerator()
    example = (tree / "rrt_example.c").read_text()
    seed_xor = int(re.search(r"#define RRT_EXAMPLE_SEED_XOR (0x[0-9A-F]+)u", example)[1], 16)
    lib = build_host_library(
        tree,
        tmp_path / "host",
        cc=cc,
        defines={"RRT_EXAMPLE_TARGET": f"{COCOTB_TARGET}u", "RRT_EXAMPLE_MAX_POLLS": "100000u"},
    )
    b = sim.build((tree / "rrt_axi.v").read_text(), "rrt_axi", sim=simulator)
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_driver",
        timeout_s=900,
        args={
            "library": str(lib),
            "driver_header": str(tree / "rrt_driver.h"),
            "scenario": COCOTB_SCENARIO.to_dict(),
            "regs": acc.regs.as_dict(),
            "base": design.base_address,
            "target": COCOTB_TARGET,
            "seed_xor": seed_xor,
        },
    )
    out = res.output
    assert res.tests == 2
    assert out.get("example_main_ok") is True and out.get("driver_errors_ok") is True, out
    assert out["count"] == COCOTB_TARGET and sum(out["nodes_per_core"]) == COCOTB_TARGET
    assert out["cycles"] > 0
    print(
        f"example: {out['count']} nodes in {out['cycles']} cycles, per core "
        f"{out['nodes_per_core']}, {out['accesses']} bus transactions from the C"
    )


def test_arm_build_with_a_run_file(tmp_path):
    """The example built to load a run file (issue 17): ``hybrid-rrt configure`` of a resampled
    ROS map for the default design as a C array, compiled in with -DRRT_EXAMPLE_RUN for the
    Cortex-A9 and linked; the file's size must be the design's (RRT_RUN_WORDS_DESIGN), which a
    compile-time check shows, and fails for a run made for 8 cores."""
    from hybrid_rrt.cli import main

    gcc, nm, _ = _arm_tools()
    ros = Path(__file__).resolve().parents[2] / "shared" / "maps" / "turtlebot3_world" / "map.yaml"
    if not ros.exists():
        if sim.in_ci():
            pytest.fail(f"{ros} is missing")
        pytest.skip(f"{ros} is missing")
    design = default_design()
    sc = design.scenario
    for n, name in ((sc.n, "run.h"), (8, "run8.h")):
        assert (
            main(
                [
                    "configure",
                    "--map",
                    str(ros),
                    "--grid",
                    "128",
                    "--n",
                    str(n),
                    "--nodes",
                    str(sc.nodes),
                    "--capacity",
                    str(design.plan().configs[0].capacity),
                    "--seed",
                    "7",
                    "--out",
                    str(tmp_path / name),
                ]
            )
            == 0
        )
    check = tmp_path / "check.c"
    check.write_text(
        '#include "rrt_axi.h"\n#include RUN\n'
        "typedef char size_ok[(RRT_RUN_WORDS == RRT_RUN_WORDS_DESIGN) ? 1 : -1];\n"
    )
    for name, ok in (("run.h", True), ("run8.h", False)):
        res = subprocess.run(
            [
                gcc,
                *ARM_CFLAGS,
                "-Wno-unused-variable",
                "-I",
                str(HDL),
                "-I",
                str(tmp_path),
                f'-DRUN="{name}"',
                "-c",
                str(check),
                "-o",
                str(tmp_path / "check.o"),
            ],
            capture_output=True,
            text=True,
        )
        assert (res.returncode == 0) == ok, (name, res.stderr)
    (tmp_path / "entry.c").write_text(ENTRY_C)
    objects = []
    for src in (HDL / "rrt_driver.c", HDL / "rrt_example.c", tmp_path / "entry.c"):
        obj = tmp_path / (src.stem + ".o")
        res = subprocess.run(
            [
                gcc,
                *ARM_CFLAGS,
                "-I",
                str(HDL),
                "-I",
                str(tmp_path),
                '-DRRT_EXAMPLE_RUN="run.h"',
                "-c",
                str(src),
                "-o",
                str(obj),
            ],
            capture_output=True,
            text=True,
        )
        assert res.returncode == 0 and not res.stderr, f"{src.name}:\n{res.stderr}"
        objects.append(str(obj))
    elf = tmp_path / "rrt_example.elf"
    res = subprocess.run(
        [gcc, *ARM_CFLAGS, "-nostartfiles", *objects, "-o", str(elf)],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0 and not res.stderr, res.stderr
    defined = subprocess.run(
        [nm, "--defined-only", str(elf)], check=True, capture_output=True, text=True
    ).stdout
    symbols = {line.split()[-1] for line in defined.splitlines()}
    assert {"rrt_load_run", "rrt_load_map", "rrt_run", "rrt_example"} <= symbols, symbols
    assert (
        subprocess.run([nm, "-u", str(elf)], check=True, capture_output=True, text=True).stdout
        == ""
    )

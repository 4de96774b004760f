"""The AXI4-Lite slave (hybrid_rrt.gateware.axi): register map, parameters, and cocotb runs of
cocotbext-axi's AxiLiteMaster against it in Verilator and Icarus (hybrid_rrt.sim.tb_axi).

The cocotb runs address the slave through :data:`DOCUMENTED`, literal offsets copied from the
register table of docs/zedboard.md (and checked against it and the generated C header), so the
decoder is tested against the documentation rather than against the code that builds it.
"""

import re
from pathlib import Path

import pytest

from hybrid_rrt import sim
from hybrid_rrt.bench import soak_axi as soak_axi_design
from hybrid_rrt.design import layout_fields
from hybrid_rrt.gateware import regmap
from hybrid_rrt.gateware.axi import (
    CFG_BASE,
    REGISTERS,
    RegisterMap,
    RrtAxiLite,
    register_map,
    register_table,
)
from hybrid_rrt.gateware.core import config_layout, config_value
from hybrid_rrt.model.core import NodeRecord
from hybrid_rrt.model.kinematics import make_kinematics
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.hdl import axi_build

DOCS = Path(__file__).resolve().parents[1] / "docs" / "zedboard.md"
HEADER = Path(__file__).resolve().parents[1] / "hdl" / "zedboard" / "rrt_axi.h"

# The documented register map of the differential design (docs/zedboard.md, rrt_axi.h), as
# literals. RM_BASE depends on the design: 0x2000 for the cocotb design below (4 cores' blocks
# end at 0x1100 and 200 records need 256 slots of 0x20 bytes: both round up to 0x2000).
DOCUMENTED = {
    "registers": {
        "ID": 0x0000,
        "INFO": 0x0004,
        "ARCH": 0x0008,
        "DEPTH": 0x000C,
        "CFG_BASE": 0x0010,
        "CFG_STRIDE": 0x0014,
        "RM_BASE": 0x0018,
        "RM_STRIDE": 0x001C,
        "CONTROL": 0x0020,
        "STATUS": 0x0024,
        "TARGET": 0x0028,
        "COUNT": 0x002C,
        "CYCLES_LO": 0x0030,
        "CYCLES_HI": 0x0034,
        "MAP_BASE": 0x0038,
        "MAP_WORDS": 0x003C,
        "MAP_SHAPE": 0x0040,
    },
    "cfg_base": 0x1000,
    "cfg_stride": 0x40,
    "cfg_fields": {
        "seed": 0x00,
        "start.x": 0x04,
        "start.y": 0x08,
        "start.theta": 0x0C,
        "lo[0]": 0x10,
        "lo[1]": 0x14,
        "hi[0]": 0x18,
        "hi[1]": 0x1C,
        "goal[0]": 0x20,
        "goal[1]": 0x24,
        "goal_bias": 0x28,
        "step": 0x2C,
        "max_turn": 0x30,
        "max_climb": 0x34,
        "max_gamma": 0x38,
    },
    "rm_base": 0x2000,
    "rm_stride": 0x20,
    "rm_fields": {
        "core": 0x00,
        "index": 0x04,
        "parent": 0x08,
        "state.x": 0x0C,
        "state.y": 0x10,
        "state.theta": 0x14,
    },
}

# The cocotb design, the one `bench soak-axi` soaks (bench.soak_axi: the same decoder): 4
# cores (hybrid, M = 1), 64 nodes each, a roadmap of 200 records (so window slots 200-255 are
# unmapped), 100 nodes built in; the test configures another plan.
BUILTIN, DEPTH, K_BUILTIN = soak_axi_design.BUILTIN, soak_axi_design.DEPTH, soak_axi_design.TARGET
AXI_PARAMS = soak_axi_design.AXI_PARAMS  # arch, m, depth, target
RUNTIME = Scenario(map="map1", kinematics="differential", n=4, seed=5, nodes=100, capacity=64)
K_RUNTIME = 120


def test_register_table_in_docstring_and_docs():
    """docs/zedboard.md has the Markdown table, the module docstring (the API reference) the
    same map as a reStructuredText list table: a header and five cells per register."""
    table = register_table("differential")
    assert table in DOCS.read_text()
    assert table.count("\n") + 1 == 2 + len(register_map("differential"))
    rst = regmap.register_list_table("differential")
    assert regmap.__doc__.endswith(rst + "\n")
    assert rst.count("\n   * - ") == 1 + len(register_map("differential"))
    assert "\n   * - 0x0024\n     - STATUS\n     - R/W1C\n     - 0x0\n     - bit 0 BUSY" in rst
    assert "\n   * - 0x1000 + 0x40\\*k + 0x28\n     - CFG[k].goal_bias\n" in rst


def test_documented_literals_match_the_docs_table():
    rows = dict(re.findall(r"^\| ([^|]+?) \| ([^|]+?) \|", DOCS.read_text(), re.MULTILINE))
    doc = {name: offset for offset, name in rows.items()}
    for name, off in DOCUMENTED["registers"].items():
        assert doc[name] == f"0x{off:04X}", name
    for name, off in DOCUMENTED["cfg_fields"].items():
        assert doc[f"CFG[k].{name}"] == f"0x1000 + 0x40*k + 0x{off:02X}", name
    for name, off in DOCUMENTED["rm_fields"].items():
        assert doc[f"RM[i].{name}"] == f"RM_BASE + 0x20*i + 0x{off:02X}", name
    documented = {
        n for n, o in doc.items() if re.fullmatch(r"0x[0-9A-F]{4}|0x1000 \+ .+|RM_BASE \+ .+", o)
    }
    assert documented == (
        set(DOCUMENTED["registers"])
        | {f"CFG[k].{n}" for n in DOCUMENTED["cfg_fields"]}
        | {f"RM[i].{n}" for n in DOCUMENTED["rm_fields"]}
    )


def test_documented_literals_match_the_c_header():
    defs = dict(
        re.findall(r"^#define (RRT_\w+)\s+(0x[0-9A-Fa-f]+)u", HEADER.read_text(), re.MULTILINE)
    )

    def macro(name):
        return name.upper().replace(".", "_").replace("[", "").replace("]", "")

    for name, off in DOCUMENTED["registers"].items():
        assert int(defs[f"RRT_REG_{name}"], 16) == off, name
    for name, off in DOCUMENTED["cfg_fields"].items():
        assert int(defs[f"RRT_CFG_{macro(name)}"], 16) == off, name
    for name, off in DOCUMENTED["rm_fields"].items():
        assert int(defs[f"RRT_RM_{macro(name)}"], 16) == off, name
    assert int(defs["RRT_CFG_BASE"], 16) == DOCUMENTED["cfg_base"]
    assert int(defs["RRT_CFG_STRIDE"], 16) == DOCUMENTED["cfg_stride"]
    assert int(defs["RRT_RM_STRIDE"], 16) == DOCUMENTED["rm_stride"]


@pytest.mark.parametrize("kin", ["differential", "quadcopter", "fixedwing"])
def test_register_rows_follow_the_layouts(kin):
    k = make_kinematics(kin)
    rows = register_map(k)
    names = [r["name"] for r in rows]
    assert names[: len(REGISTERS)] == list(REGISTERS)
    assert [int(r["offset"], 16) for r in rows[: len(REGISTERS)]] == list(REGISTERS.values())
    cfg = layout_fields(config_layout(k))
    cfg_rows = [r for r in rows if r["name"].startswith("CFG[k].")]
    assert [r["name"][7:] for r in cfg_rows] == [f["name"] for f in cfg]
    stride = 4 * (1 << (len(cfg) - 1).bit_length())
    assert [r["offset"] for r in cfg_rows] == [
        f"0x1000 + 0x{stride:X}*k + 0x{4 * j:02X}" for j in range(len(cfg))
    ]
    rm_rows = [r["name"][6:] for r in rows if r["name"].startswith("RM[i].")]
    assert rm_rows == ["core", "index", "parent"] + [f"state.{f}" for f in k.fields]
    assert len(names) == len(set(names))


def test_register_map_geometry():
    k = make_kinematics("differential")
    # the default design
    regs = RegisterMap(k, n=4, depth=2048, index_bits=9, core_bits=2, coord_bits=15)
    assert (regs.cfg_stride, regs.rm_stride, regs.rm_base) == (0x40, 0x20, 0x10000)
    assert (regs.addr_bits, regs.aperture) == (17, 0x20000)
    assert regs.config_address(3, "max_gamma") == 0x1000 + 3 * 0x40 + 14 * 4
    assert regs.record_address(2047, "state.theta") == 0x10000 + 2047 * 0x20 + 5 * 4
    small = RegisterMap(k, n=2, depth=100, index_bits=6, core_bits=1, coord_bits=15)
    assert (small.window_slots, small.rm_base, small.addr_bits) == (128, 0x2000, 14)
    # the configuration block ends below the window, the window below the aperture's end
    assert CFG_BASE + small.n * small.cfg_stride <= small.rm_base
    assert small.rm_base + small.window_slots * small.rm_stride <= small.aperture
    wing = RegisterMap(
        make_kinematics("fixedwing"), n=16, depth=65536, index_bits=12, core_bits=4, coord_bits=14
    )
    assert (wing.cfg_stride, wing.rm_stride) == (0x80, 0x20)
    assert (wing.rm_base, wing.aperture) == (0x200000, 0x400000)


def test_register_map_errors():
    k = make_kinematics("differential")
    with pytest.raises(ValueError, match=r"^Cores must be an integer from 1 to 255, not 0$"):
        RegisterMap(k, n=0, depth=10, index_bits=4, core_bits=1, coord_bits=15)
    with pytest.raises(
        ValueError,
        match=r"^Depth must be an integer from 1 to 65536, "
        r"not 65537$",
    ):
        RegisterMap(k, n=1, depth=65537, index_bits=4, core_bits=1, coord_bits=15)
    regs = RegisterMap(k, n=4, depth=200, index_bits=6, core_bits=2, coord_bits=15)
    with pytest.raises(ValueError, match=r"^Core must be from 0 to 3, not 4$"):
        regs.config_address(4, "seed")
    with pytest.raises(ValueError, match=r"^Record index must be from 0 to 199, not 200$"):
        regs.record_address(200, "core")
    with pytest.raises(ValueError, match=r"^No field 'speed'; fields are seed, start.x, "):
        regs.config_address(0, "speed")


def test_config_words_and_record_decoding():
    plan = BUILTIN.plan()
    kin = plan.kinematics
    regs = RegisterMap(kin, n=4, depth=200, index_bits=6, core_bits=2, coord_bits=15)
    cfg = plan.configs[1]
    words = regs.config_words(config_value(cfg))
    names = [f["name"] for f in regs.config_fields]
    assert words[names.index("seed")] == cfg.seed
    assert words[names.index("start.x")] == cfg.start[0]
    assert words[names.index("hi[1]")] == cfg.region.hi[1]
    assert words[names.index("step")] == kin.params["step"]
    # positions are unsigned coord_bits-bit fields (every node lies on the map), angles signed
    assert [(f["width"], f["signed"]) for f in regs.record_fields[3:]] == [
        (15, False),
        (15, False),
        (16, True),
    ]
    rec = NodeRecord(3, 45, 17, (1234, 32767, -25000))
    raw = [3, 45, 17, 1234, 32767, -25000 & 0xFFFF]
    assert regs.decode_record(raw) == (rec.core, rec.index, rec.parent, rec.state)
    sign_extended = [3, 45, 17, 1234 | 0xFFFF8000, 32767, -25000 & 0xFFFFFFFF]
    assert regs.decode_record(sign_extended) == (3, 45, 17, (1234, 32767, -25000))


def test_accelerator_parameters():
    plan = BUILTIN.plan()
    dut = RrtAxiLite(plan, **AXI_PARAMS)
    assert dut.regs.depth == DEPTH and dut.target == K_BUILTIN
    assert len(dut.s_axi_awaddr) == len(dut.s_axi_araddr) == dut.regs.addr_bits == 14
    info = dut.info_words()
    assert info["INFO"] == 4 | 15 << 8 | 6 << 16 | 0 << 24
    assert info["ARCH"] == 2 | 1 << 8
    assert RrtAxiLite(plan, arch="hierarchical").target == 256  # default: the depth
    with pytest.raises(TypeError, match=r"^Plan must be an ExplorationPlan, not 'map1'$"):
        RrtAxiLite("map1", arch="hybrid", m=1)
    with pytest.raises(
        ValueError,
        match=r"^Architecture must be one of hierarchical, "
        r"combinatorial, hybrid, not 'core'$",
    ):
        RrtAxiLite(plan, arch="core")
    with pytest.raises(
        ValueError,
        match=r"^Target must be an integer from 0 to 65535, "
        r"not -1$",
    ):
        RrtAxiLite(plan, arch="hybrid", m=1, target=-1)
    with pytest.raises(TypeError, match=r"^Target must be an integer, not True$"):
        RrtAxiLite(plan, arch="hybrid", m=1, target=True)


@pytest.mark.sim
def test_axi_slave_in_both_simulators():
    """configure_and_run, bus_errors, handshakes, busy_refusal_soft_reset (tb_axi) in Verilator
    and in Icarus, at the documented addresses; both must count the same cycles."""
    for simulator in sim.SIMULATORS:
        sim.require(simulator)  # in CI a missing simulator fails the test
    cycles = {}
    for simulator in sim.SIMULATORS:
        b, dut = axi_build(BUILTIN.plan(), sim=simulator, **AXI_PARAMS)
        assert dut.regs.rm_base == DOCUMENTED["rm_base"]
        res = sim.run(
            b,
            "hybrid_rrt.sim.tb_axi",
            args={
                "builtin": BUILTIN.to_dict(),
                "runtime": RUNTIME.to_dict(),
                "target_builtin": K_BUILTIN,
                "target": K_RUNTIME,
                "regs": dut.regs.as_dict(),
                "info": dut.info_words(),
                "addresses": DOCUMENTED,
                "settle": 100,
            },
        )
        out = res.output
        assert res.tests == 4, simulator
        for test in ("configure_and_run", "bus_errors", "handshakes", "busy_refusal_soft_reset"):
            assert out.get(f"{test}_ok") is True, (simulator, test)
        assert sum(out["nodes_per_core"]) == K_RUNTIME
        cycles[simulator] = (out["cycles"], out["button_cycles"], out["after_reset_cycles"])
        assert min(cycles[simulator]) > 0, simulator
    assert cycles["verilator"] == cycles["icarus"], (
        f"Verilator and Icarus disagree on the cycle counts: {cycles}"
    )


@pytest.mark.sim
def test_axi_random_traffic_against_the_model():
    """Random accesses (hybrid_rrt.sim.tb_axi_traffic: mixed reads and writes, unmapped,
    misaligned, partial, refused while busy, pause generators on all five channels, a watchdog
    on every access), 2,000 in Verilator and 500 from the same seed in Icarus
    (a quarter of the time: Icarus runs this slave at a third of Verilator's speed), every
    response checked against the register model: no mismatch, and every kind of access
    present. Then, in Verilator, two wrong models
    (no refusal expected; misaligned expected to be SLVERR) must each report mismatches, so the
    comparison is shown to fail when the model and the slave disagree, and a watchdog too short
    for the pauses must fail the run, so the hang check is shown to fire."""
    from hybrid_rrt.bench.soak_axi import soak_axi

    for simulator in sim.SIMULATORS:
        sim.require(simulator)
    for simulator, count in (("verilator", 2000), ("icarus", 500)):
        out = soak_axi(transactions=count, seed=7, sim=simulator, opt="fast-build")
        assert out["transactions"] == count and out["reads"] + out["writes"] == count, simulator
        assert out["mismatches"] == 0, (simulator, out["examples"])
        assert out["ok"], simulator
        for kind in ("refused", "misaligned", "unmapped", "runs", "soft_resets", "slverr"):
            assert out[kind] > 0, (simulator, kind)
    for mutant in ("refusal", "misaligned"):
        out = soak_axi(transactions=500, seed=7, sim="verilator", mutant=mutant, opt="fast-build")
        assert out["mismatches"] > 0 and not out["ok"], mutant
    # the watchdog can fire: with 2 cycles allowed per access and every channel paused most
    # of the time, an access takes longer and the cocotb test fails
    with pytest.raises(sim.SimulationFailed):
        soak_axi(
            transactions=200,
            seed=7,
            sim="verilator",
            pause=250,
            tx_timeout_cycles=2,
            opt="fast-build",
        )

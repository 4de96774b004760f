"""The ZedBoard build tree (hybrid_rrt.zedboard, ``hybrid-rrt build zedboard``): part, clock,
pins against boards/zedboard.py (hybrid_rrt.boards), the block design Tcl, the C header, the
CLI, and the top level simulated with a stand-in for the Vivado block design."""

import gc
import hashlib
import json
import os
import re
import shutil
import subprocess
import warnings
from pathlib import Path

import pytest

from hybrid_rrt import sim
from hybrid_rrt.boards.zedboard import ZedBoardPlatform
from hybrid_rrt.cli import main
from hybrid_rrt.gateware.axi import CONTROL_BITS, ID_VALUE, REGISTERS, STATUS_BITS
from hybrid_rrt.gateware.unused import mark_used
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.zedboard import RESOURCES_FILE, TREE_FILES, ZedboardDesign, build_files
from hybrid_rrt.zedboard.platform import ps_platform
from hybrid_rrt.zedboard.top import LEDS, ZedboardTop

PART = "xc7z020clg484-1"
SMALL = Scenario(map="map1", kinematics="differential", n=2, seed=2, nodes=60, capacity=64)
SMALL_ARGS = ["--n", "2", "--m", "1", "--nodes", "60", "--capacity", "64", "--seed", "2"]


@pytest.fixture(scope="module")
def small():
    design = ZedboardDesign(scenario=SMALL, arch="hybrid", m=1)
    return design, design.accelerator(), build_files(design)


_LOC = re.compile(r'^set_property LOC (\S+) \[get_ports "(.+)"\]$')
_ATTR = re.compile(r'^set_property (\w+) "([^"]*)" \[get_ports "(.+)"\]$')
_CLOCK = re.compile(r'^create_clock -name (\S+) -period (\S+) \[get_nets "(.+)"\]$')


def parse_xdc(text):
    ports, clocks = {}, []
    for line in text.splitlines():
        if m := _LOC.match(line):
            ports.setdefault(m[2], {})["LOC"] = m[1]
        elif m := _ATTR.match(line):
            ports.setdefault(m[3], {})[m[1]] = m[2]
        elif m := _CLOCK.match(line):
            clocks.append((m[1], float(m[2]), m[3]))
    return ports, clocks


def test_tree_files(small):
    design, acc, files = small
    assert list(files) == [name for name, _ in TREE_FILES]
    repo = str(Path(__file__).resolve().parents[1])
    for name, text in files.items():
        assert text.endswith("\n"), name
        assert repo not in text, f"{name} names the checkout"
    assert "module rrt_axi(" in files["rrt_axi.v"]
    assert "module zedboard_top(" in files["zedboard_top.v"]
    top = files["zedboard_top.v"]
    assert "system_wrapper ps (" in top and "rrt_axi rrt (" in top
    a = acc.regs.addr_bits
    assert f".s_axi_awaddr(axi_awaddr[{a - 1}:0])" in top
    manifest = json.loads(files["rrt_axi.json"])
    assert manifest["part"] == PART and manifest["top"] == "zedboard_top"
    assert manifest["register_map"] == acc.regs.as_dict()
    assert manifest["design_registers"] == acc.info_words()
    assert manifest["base_address"] == 0x43C00000 and manifest["aperture"] == 0x8000
    assert acc.regs.table() in files["README.md"]


def test_tcl_part_clock_and_ps(small):
    design, acc, files = small
    build = files["build.tcl"]
    assert f"set part {PART}\n" in build and "-part $part" in build
    assert ZedBoardPlatform().part == PART
    assert "source [file join $here system_bd.tcl]" in build
    assert "add_files -norecurse [make_wrapper -files $bd_file -top]" in build
    assert "set_property top zedboard_top [current_fileset]" in build
    for src in ("rrt_axi.v", "zedboard_top.v"):
        assert f"[file join $here {src}]" in build
    assert "add_files -fileset constrs_1" in build and "[file join $here zedboard_top.xdc]" in build
    assert "write_hw_platform -fixed -include_bit" in build
    bd = files["system_bd.tcl"]
    assert "create_bd_cell -type ip -vlnv xilinx.com:ip:processing_system7:5.5" in bd
    assert "CONFIG.preset {ZedBoard}" in bd
    for prop in (
        "PCW_FPGA0_PERIPHERAL_FREQMHZ {100}",
        "PCW_USE_M_AXI_GP0 {1}",
        "PCW_USE_FABRIC_INTERRUPT {1}",
        "PCW_IRQ_F2P_INTR {1}",
    ):
        assert f"CONFIG.{prop}" in bd, prop
    assert "apply_bd_automation -rule xilinx.com:bd_rule:processing_system7" in bd
    assert bd.count("CONFIG.FREQ_HZ {100000000}") == 2  # M_AXI and FCLK_CLK0: 100 MHz
    assert "CONFIG.PROTOCOL {AXI4LITE}" in bd
    assert "CONFIG.SENSITIVITY {LEVEL_HIGH}" in bd
    assert ("connect_bd_net $irq [get_bd_pins processing_system7_0/IRQ_F2P]") in bd
    assert (
        "assign_bd_address -offset 0x43c00000 -range 0x00008000 \\\n"
        "        -target_address_space [get_bd_addr_spaces processing_system7_0/Data] \\\n"
        "        [get_bd_addr_segs M_AXI/Reg] -force"
    ) in bd
    # every port the top expects from the block design is created in it
    for port in ("M_AXI", "FCLK_CLK0", "peripheral_reset", "IRQ_F2P"):
        assert re.search(rf"create_bd_(intf_)?port .*\b{port}\]", bd), port
    assert files["build.sh"].startswith("#!/bin/sh\n")
    assert "vivado -mode batch -nojournal -log vivado.log -source build.tcl" in files["build.sh"]


@pytest.mark.parametrize("vadj", ["1.8", "3.3"])
def test_xdc_pins_and_clock_from_the_platform(small, vadj):
    design, acc, files = small
    if vadj != "1.8":
        design = ZedboardDesign(scenario=SMALL, arch="hybrid", m=1, vadj=vadj)
        files = build_files(design)
    ports, clocks = parse_xdc(files["zedboard_top.xdc"])
    platform = ZedBoardPlatform(vadj=vadj)
    want = {f"led_{k}__io": platform.lookup("led", k) for k in range(8)}
    want["button_center_0__io"] = platform.lookup("button_center", 0)
    want["clk100_0__io"] = platform.lookup("clk100", 0)
    assert set(ports) == set(want), "the XDC constrains exactly the LEDs, BTNC and GCLK"
    for port, res in want.items():
        assert ports[port]["LOC"] == res.ios[0].names[0], port
        assert ports[port]["IOSTANDARD"] == res.attrs["IOSTANDARD"], port
    assert (
        ports["button_center_0__io"]["IOSTANDARD"] == {"1.8": "LVCMOS18", "3.3": "LVCMOS33"}[vadj]
    )
    assert ports["clk100_0__io"]["LOC"] == "Y9"
    assert len(clocks) == 1
    name, period, net = clocks[0]
    assert net == "clk100_0__io" and period == pytest.approx(10.0)
    assert period == pytest.approx(1e9 / platform.lookup("clk100", 0).clock.frequency)
    # the PS's pins are the processing_system7 IP's business
    assert "DDR_" not in files["zedboard_top.xdc"] and "FIXED_IO_" not in files["zedboard_top.xdc"]


def test_c_header(small, tmp_path):
    design, acc, files = small
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        sim.unavailable("a C compiler", "neither cc nor gcc is on PATH")
    (tmp_path / "rrt_axi.h").write_text(files["rrt_axi.h"])
    regs = acc.regs
    checks = {f"RRT_REG_{k}": v for k, v in REGISTERS.items()}
    checks.update({f"RRT_CONTROL_{k}": 1 << v for k, v in CONTROL_BITS.items()})
    checks.update({f"RRT_STATUS_{k}": 1 << v for k, v in STATUS_BITS.items()})
    checks.update(
        {
            "RRT_ID_VALUE": ID_VALUE,
            "RRT_BASE_ADDRESS": 0x43C00000,
            "RRT_APERTURE": regs.aperture,
            "RRT_N_CORES": 2,
            "RRT_DEPTH": regs.depth,
            "RRT_INFO": acc.info_words()["INFO"],
            "RRT_ARCH": acc.info_words()["ARCH"],
            "RRT_TARGET_RESET": 60,
            "RRT_CFG(1, RRT_CFG_START_THETA)": regs.config_address(1, "start.theta"),
            "RRT_CFG(0, RRT_CFG_MAX_GAMMA)": regs.config_address(0, "max_gamma"),
            "RRT_RM(5, RRT_RM_STATE_Y)": regs.record_address(5, "state.y"),
            "RRT_RM(0, RRT_RM_PARENT)": regs.record_address(0, "parent"),
        }
    )
    body = "\n".join(f'    printf("%s %lu\\n", "{k}", (unsigned long)({k}));' for k in checks)
    (tmp_path / "t.c").write_text(
        f'#include <stdio.h>\n#include "rrt_axi.h"\nint main(void) {{\n{body}\n    return 0;\n}}\n'
    )
    subprocess.run(
        [cc, "-std=c99", "-Wall", "-Werror", "-o", str(tmp_path / "t"), str(tmp_path / "t.c")],
        check=True,
        cwd=tmp_path,
    )
    out = subprocess.run([str(tmp_path / "t")], check=True, capture_output=True, text=True).stdout
    got = {line.rsplit(" ", 1)[0]: int(line.rsplit(" ", 1)[1]) for line in out.splitlines()}
    assert got == checks


def _never_used(run):
    """``run()``'s result and the "created but never used" warnings of this package's objects
    it left (garbage of earlier tests collected first, so only its own are counted)."""
    gc.collect()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = run()
        gc.collect()
    return result, [
        str(w.message)
        for w in caught
        if "created but never used" in str(w.message) and "hybrid_rrt" in str(w.filename)
    ]


def test_cli_build(tmp_path, capsys):
    out = tmp_path / "tree"
    rc, unused = _never_used(
        lambda: main(["build", "zedboard", *SMALL_ARGS, "--out", str(out), "--json"])
    )
    assert rc == 0
    assert unused == []  # the address check's accelerator is marked, not left to warn
    info = json.loads(capsys.readouterr().out)
    assert info["files"] == [name for name, _ in TREE_FILES]
    assert info["n"] == 2 and info["m"] == 1 and info["vivado"] is None
    assert sorted(os.listdir(out)) == sorted(info["files"])
    assert os.access(out / "build.sh", os.X_OK)
    design = ZedboardDesign(scenario=SMALL, arch="hybrid", m=1)
    assert (out / "rrt_axi.v").read_text() == build_files(design)["rrt_axi.v"]


def test_cli_build_with_resources(tmp_path, capsys, monkeypatch):
    """--resources: the accelerator's blocks (the system's and the AXI slave) synthesised,
    here with each Yosys run replaced by figures made from the block's name, and the report
    written to resources.json with the SHA-256 of the tree's rrt_axi.v."""
    from hybrid_rrt import synth

    seen = []

    def fake(text, top, **kw):
        assert f"module {top}(" in text
        seen.append(top)
        lut = {"slave": 700, "network": 300, "map_1port": 0}.get(
            top.removeprefix("rrt_block_"), 2000
        )
        return synth.Resources(lut=lut, ff=lut // 2, bram18=1, logic_levels=len(top))

    monkeypatch.setattr(synth, "synthesize_verilog", fake)
    out = tmp_path / "tree"
    assert main(["build", "zedboard", *SMALL_ARGS, "--resources", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert sorted(seen) == [
        "rrt_block_collision2",  # the two cores share a collision checker
        "rrt_block_cordic2",
        "rrt_block_core",
        "rrt_block_map_1port",  # which reads the map through one port
        "rrt_block_network",
        "rrt_block_slave",
    ]
    assert sorted(os.listdir(out)) == sorted([*(n for n, _ in TREE_FILES), RESOURCES_FILE[0]])
    report = json.loads((out / RESOURCES_FILE[0]).read_text())
    sha = hashlib.sha256((out / "rrt_axi.v").read_bytes()).hexdigest()
    assert report["verilog_sha256"] == sha and report["verilog"] == "rrt_axi.v"
    assert report["slave"] == {
        **dict.fromkeys(report["slave"], 0),
        "lut": 700,
        "ff": 350,
        "bram18": 1,
        "bram18_equivalent": 1,
        "logic_levels": len("rrt_block_slave"),
        "count": 1,
    }
    # 2 cores x 2000 + a CORDIC 2000 + a collision checker 2000 + network 300 + one map
    # memory 0 + slave 700
    assert report["lut"] == 9000 and report["cores"]["count"] == 2
    assert report["design"] == "hybrid N=2, M=1, differential on map1, 60 nodes"
    assert "Yosys, per block: 9000 LUT (16.9%)" in text and "fits xc7z020: yes" in text
    # without --resources the tree has no report
    again = tmp_path / "again"
    assert main(["build", "zedboard", *SMALL_ARGS, "--out", str(again)]) == 0
    assert RESOURCES_FILE[0] not in os.listdir(again)


@pytest.mark.slow
def test_slave_block_keeps_the_slave():
    """The slave block (Yosys, a 2-core accelerator): the system's ports as the block's keep
    every configuration register (2 cores' layouts, TARGET) and the read multiplexers, so the
    block is not optimised away; its stand-in system has no logic (no DSP, no block RAM)."""
    from hybrid_rrt import synth
    from hybrid_rrt.gateware.core import config_layout

    acc = ZedboardDesign(scenario=SMALL, arch="hybrid", m=1).accelerator()
    r = synth.synthesize(synth.slave_as_built(acc), "rrt_block_slave")
    mark_used(acc)
    config_bits = config_layout(SMALL.plan().kinematics).size
    assert r.ff >= 2 * config_bits + 16 + 64  # configurations, TARGET, the cycle counter
    assert r.lut > 300 and r.dsp == 0 and r.bram18_equivalent == 0


def test_cli_build_errors(tmp_path, capsys):
    out = str(tmp_path / "t")
    assert main(["build", "zedboard", "--arch", "core", "--out", out]) == 2
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: --arch core is one core without a roadmap; the Zedboard build "
        "needs a system: hierarchical, combinatorial or hybrid\n"
    )
    rc, unused = _never_used(
        lambda: main(
            ["build", "zedboard", *SMALL_ARGS, "--base-address", "0x43C01000", "--out", out]
        )
    )
    assert rc == 2 and unused == []
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: Base address 0x43c01000 is not aligned to the slave's "
        "0x8000-byte aperture\n"
    )
    assert (
        main(["build", "zedboard", *SMALL_ARGS, "--base-address", "0x10000000", "--out", out]) == 2
    )
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: argument --base-address: expected a 4 KiB-aligned address in "
        "M_AXI_GP0's range 0x40000000 to 0x7FFFFFFF, not '0x10000000'\n"
    )
    assert main(["build", "zedboard", "--arch", "hybrid", "--m", "17", "--out", out]) == 2
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: --m must be between 0 and --n (16), not 17\n"
    )
    assert main(["build", "pynq", "--out", out]) == 2
    assert "invalid choice: 'pynq'" in capsys.readouterr().err
    with pytest.raises(
        ValueError,
        match=r"^The Zedboard design needs a system: hierarchical, "
        r"combinatorial or hybrid, not 'core'$",
    ):
        ZedboardDesign(scenario=SMALL, arch="core")
    with pytest.raises(
        ValueError,
        match=r"^Nodes must be from 1 to 65535 \(the TARGET "
        r"register\), not 70000$",
    ):
        ZedboardDesign(scenario=Scenario(nodes=70000, n=4))


def test_cli_run_needs_vivado(tmp_path, capsys, monkeypatch):
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))
    out = tmp_path / "tree"
    assert main(["build", "zedboard", *SMALL_ARGS, "--out", str(out), "--run"]) == 2
    assert capsys.readouterr().err == (
        "hybrid-rrt: error: --run needs Vivado, and vivado is not on PATH: build the tree "
        "without --run and run its build.sh where Vivado is installed\n"
    )
    assert not out.exists()  # found before any work: nothing written
    # a stand-in vivado: --run calls it in the tree with build.tcl, and passes its exit code on
    fake = empty / "vivado"
    fake.write_text('#!/bin/sh\necho "$PWD $*" > vivado.args\nexit 3\n')
    fake.chmod(0o755)
    assert main(["build", "zedboard", *SMALL_ARGS, "--out", str(out), "--run"]) == 1
    assert (out / "vivado.args").read_text() == (
        f"{out} -mode batch -nojournal -log vivado.log -source build.tcl\n"
    )
    assert "vivado exited with 3" in capsys.readouterr().out


def test_top_parameters():
    with pytest.raises(
        ValueError,
        match=r"^Address bits must be an integer from 12 to 32, "
        r"not 40$",
    ):
        ZedboardTop(40)
    with pytest.raises(
        ValueError,
        match=r"^Debounce bits must be an integer from 1 to 32, "
        r"not 0$",
    ):
        ZedboardTop(14, debounce_bits=0)
    assert len(LEDS) == 8


# A stand-in for Vivado's block design wrapper (ports as make_wrapper names them: DDR_*,
# FIXED_IO_*, <interface>_<signal>), with a 100 MHz FCLK_CLK0, a reset, an AXI4-Lite master
# and the checks; Xilinx's IBUF/OBUFT as plain logic.
_STUB = r"""
`timescale 1ns/1ps
module tb;
  reg clk100 = 0;
  always #5 clk100 = ~clk100;
  reg button = 0;
  wire [7:0] led;
  zedboard_top dut(.clk100_0__io(clk100), .button_center_0__io(button),
    .led_0__io(led[0]), .led_1__io(led[1]), .led_2__io(led[2]), .led_3__io(led[3]),
    .led_4__io(led[4]), .led_5__io(led[5]), .led_6__io(led[6]), .led_7__io(led[7]));
  integer toggles5 = 0, toggles7 = 0;
  always @(led[5]) toggles5 = toggles5 + 1;
  always @(led[7]) toggles7 = toggles7 + 1;
  initial begin #4000000 $display("TIMEOUT"); $finish; end
endmodule

module system_wrapper(
  inout [14:0] DDR_addr, inout [2:0] DDR_ba, inout DDR_cas_n, inout DDR_ck_n, inout DDR_ck_p,
  inout DDR_cke, inout DDR_cs_n, inout [3:0] DDR_dm, inout [31:0] DDR_dq,
  inout [3:0] DDR_dqs_n, inout [3:0] DDR_dqs_p, inout DDR_odt, inout DDR_ras_n,
  inout DDR_reset_n, inout DDR_we_n, inout FIXED_IO_ddr_vrn, inout FIXED_IO_ddr_vrp,
  inout [53:0] FIXED_IO_mio, inout FIXED_IO_ps_clk, inout FIXED_IO_ps_porb,
  inout FIXED_IO_ps_srstb,
  output FCLK_CLK0, output [0:0] peripheral_reset, input [0:0] IRQ_F2P,
  output [31:0] M_AXI_araddr, output [2:0] M_AXI_arprot, input M_AXI_arready,
  output M_AXI_arvalid, output [31:0] M_AXI_awaddr, output [2:0] M_AXI_awprot,
  input M_AXI_awready, output M_AXI_awvalid, output M_AXI_bready, input [1:0] M_AXI_bresp,
  input M_AXI_bvalid, input [31:0] M_AXI_rdata, output M_AXI_rready, input [1:0] M_AXI_rresp,
  input M_AXI_rvalid, output [31:0] M_AXI_wdata, input M_AXI_wready,
  output [3:0] M_AXI_wstrb, output M_AXI_wvalid);
  reg clk = 0;
  always #5 clk = ~clk;
  reg rst = 1;
  assign FCLK_CLK0 = clk;
  assign peripheral_reset = rst;
  reg [31:0] araddr = 0, awaddr = 0, wdata = 0;
  reg arvalid = 0, rready = 0, awvalid = 0, wvalid = 0, bready = 0;
  assign M_AXI_araddr = araddr; assign M_AXI_arvalid = arvalid; assign M_AXI_rready = rready;
  assign M_AXI_awaddr = awaddr; assign M_AXI_awvalid = awvalid; assign M_AXI_wdata = wdata;
  assign M_AXI_wvalid = wvalid; assign M_AXI_bready = bready; assign M_AXI_wstrb = 4'hf;
  assign M_AXI_arprot = 0; assign M_AXI_awprot = 0;
  reg [31:0] data; reg [1:0] resp; integer i;

  task rd(input [31:0] addr);
    begin
      araddr <= BASE | addr; arvalid <= 1;
      @(posedge clk); while (!M_AXI_arready) @(posedge clk);
      arvalid <= 0; rready <= 1;
      @(posedge clk); while (!M_AXI_rvalid) @(posedge clk);
      data = M_AXI_rdata; resp = M_AXI_rresp; rready <= 0;
    end
  endtask
  task wr(input [31:0] addr, input [31:0] value);
    begin
      awaddr <= BASE | addr; awvalid <= 1; wdata <= value; wvalid <= 1;
      @(posedge clk); while (!(M_AXI_awready && M_AXI_wready)) @(posedge clk);
      awvalid <= 0; wvalid <= 0; bready <= 1;
      @(posedge clk); while (!M_AXI_bvalid) @(posedge clk);
      resp = M_AXI_bresp; bready <= 0;
    end
  endtask
  task fail(input [8*40:1] what);
    begin $display("FAIL %0s: data %h resp %0d", what, data, resp); $finish; end
  endtask

  initial begin
    repeat (5) @(posedge clk);
    if (tb.led[6] !== 1) fail("LD6 shows the reset");
    rst <= 0;
    repeat (300) @(posedge clk);
    if (tb.led[6] !== 0 || tb.led[0] !== 0 || tb.led[1] !== 0) fail("LEDs after reset");
    rd(ID); if (data !== ID_VALUE || resp !== 0) fail("ID");
    rd(TARGET); if (data !== K || resp !== 0) fail("TARGET reset value");
    tb.button = 1;                                   // BTNC: a bouncing press, then held
    repeat (2) @(posedge clk); tb.button = 0; repeat (1) @(posedge clk); tb.button = 1;
    repeat (40) @(posedge clk); tb.button = 0;
    for (i = 0; i < 100 && tb.led[0] !== 1; i = i + 1) @(posedge clk);
    if (tb.led[0] !== 1) fail("BTNC did not start a run (LD0)");
    rd(STATUS); if (data !== BUSY) fail("STATUS while busy");
    for (i = 0; i < 200000 && IRQ_F2P !== 1; i = i + 1) @(posedge clk);
    if (IRQ_F2P !== 1) fail("no interrupt");
    if (tb.led[1] !== 1 || tb.led[0] !== 0 || tb.led[3] !== 1) fail("LEDs after the run");
    rd(COUNT); if (data !== K) fail("COUNT");
    rd(STATUS); if (data !== (DONE | IRQ)) fail("STATUS after the run");
    wr(STATUS, IRQ); if (resp !== 0) fail("clearing the interrupt");
    @(posedge clk);
    if (IRQ_F2P !== 0 || tb.led[3] !== 0) fail("interrupt not cleared");
    wr(32'h38, 0); if (resp !== 2) fail("unmapped write");
    @(posedge clk);
    if (tb.led[4] !== 1) fail("LD4 shows the error");
    if (tb.toggles5 < 4 || tb.toggles7 < 4) fail("heartbeats");
    rd(ID); if (data !== ID_VALUE) fail("ID after the error");
    $display("ZEDBOARD TOP OK"); $finish;
  end
endmodule

module IBUF(input I, output O); assign O = I; endmodule
module OBUFT(input I, input T, output O); assign O = T ? 1'bz : I; endmodule
"""


@pytest.mark.sim
def test_top_simulated_with_a_block_design_stand_in(tmp_path, small):
    """The top's wiring in Icarus: AXI from the 'PS' reaches the slave (the address bits above
    the aperture are dropped), BTNC starts a run with the built-in configuration, LEDs, IRQ."""
    sim.require("icarus")
    design, acc, files = small
    top = ps_platform().build(
        ZedboardTop(acc.regs.addr_bits, debounce_bits=3, heartbeat_bits=4),
        name="zedboard_top",
        do_build=False,
        emit_src=False,
    )
    (tmp_path / "top.v").write_text(sim.fix_time0(top.files["zedboard_top.v"]))
    (tmp_path / "acc.v").write_text(sim.fix_time0(files["rrt_axi.v"]))
    params = {
        "BASE": 0x43C00000,
        "ID_VALUE": ID_VALUE,
        "K": 60,
        "ID": REGISTERS["ID"],
        "TARGET": REGISTERS["TARGET"],
        "COUNT": REGISTERS["COUNT"],
        "STATUS": REGISTERS["STATUS"],
        "BUSY": 1 << STATUS_BITS["BUSY"],
        "DONE": 1 << STATUS_BITS["DONE"],
        "IRQ": 1 << STATUS_BITS["IRQ"],
    }
    defs = "".join(f"  localparam [31:0] {k} = 32'h{v:08X};\n" for k, v in params.items())
    stub = _STUB.replace("  reg clk = 0;\n", defs + "  reg clk = 0;\n", 1)
    (tmp_path / "stub.v").write_text(stub)
    comp = subprocess.run(
        ["iverilog", "-g2012", "-o", "tb.vvp", "-s", "tb", "stub.v", "top.v", "acc.v"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert comp.returncode == 0, comp.stderr
    assert "Port" not in comp.stderr, comp.stderr  # no port width mismatches
    run = subprocess.run(
        ["vvp", "-n", "tb.vvp"], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert "ZEDBOARD TOP OK" in run.stdout, run.stdout[-2000:]

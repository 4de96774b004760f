"""``hybrid-rrt resources`` of a system: per-block synthesis, the network and the cores apart.

The Yosys test uses the ordinary synthesis cache (``$HYBRID_RRT_SYNTH_CACHE`` or
``~/.cache/hybrid_rrt/synth``): cold, its three blocks take about a minute of Yosys; warm, a
few seconds of Verilog conversion.
"""

import json

import pytest
from amaranth.hdl import Module
from amaranth.lib import wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from hybrid_rrt import synth
from hybrid_rrt.cli import main
from hybrid_rrt.gateware.system import RrtSystem
from hybrid_rrt.gateware.unused import mark_used
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.verilog import emit_verilog

SUMMED = ("lut", "ff", "carry4", "dsp", "bram18", "bram36", "bram18_equivalent", "lutram")
FIGURES = SUMMED + ("logic_levels", "path_luts", "path_carry4")
ARGV = [
    "resources",
    "--arch",
    "hierarchical",
    "--n",
    "2",
    "--map",
    "map1",
    "--kinematics",
    "differential",
    "--nodes",
    "200",
    "--json",
]


def _system(n, arch="hierarchical", **kw):
    sc = Scenario(map="map1", kinematics="differential", n=n, seed=1, nodes=100 * n)
    return RrtSystem(sc.plan(), arch=arch, **kw)


@pytest.mark.slow
def test_resources_json_of_a_system_splits_network_and_cores(capsys):
    assert main(ARGV) == 0
    stdout, stderr = capsys.readouterr()
    out = json.loads(stdout)
    assert out["arch"] == "hierarchical" and out["n"] == 2
    parts = ("cores", "cordic", "collision", "network", "maps")
    for kind in parts:
        assert set(FIGURES) <= set(out[kind]), kind
    assert (
        out["cores"]["count"],
        out["cordic"]["count"],
        out["collision"]["count"],
        out["network"]["count"],
        out["maps"]["count"],
    ) == (2, 1, 1, 1, 1)  # the two cores share a CORDIC and a collision checker
    for k in SUMMED:  # the total is the sum of the parts
        assert out[k] == sum(out[kind][k] for kind in parts), k
        for kind in parts:  # a part is its blocks times their counts
            assert out[kind][k] == sum(
                b[k] * b["count"] for b in out["blocks"].values() if b["kind"] == kind
            ), (kind, k)
    assert out["logic_levels"] == max(out[kind]["logic_levels"] for kind in parts)
    assert out["cores"]["dsp"] > 0 and out["cores"]["lut"] > out["network"]["lut"] > 0
    assert out["network"]["ff"] > 0 and out["maps"]["bram18_equivalent"] > 0
    assert out["fits_xc7z020"] is True
    assert out["utilisation"]["lut"] == round(out["lut"] / synth.XC7Z020["lut"], 4)
    assert out["method"].startswith("per block") and "x 2" in out["method"]
    assert "Left out" in out["method"] and "approximation" in out["method"]
    blocks = [line for line in stderr.splitlines() if line.startswith("hybrid-rrt: block ")]
    assert [b.split()[2] for b in blocks] == ["1/5:", "2/5:", "3/5:", "4/5:", "5/5:"]

    assert main(ARGV) == 0  # every block now comes from the cache
    again, stderr = capsys.readouterr()
    blocks = [line for line in stderr.splitlines() if line.startswith("hybrid-rrt: block ")]
    assert len(blocks) == 5 and all("cached result" in b for b in blocks)
    assert "synthesising" not in stderr
    assert json.loads(again) == out


def test_resources_text_of_a_core_is_unchanged_by_the_system_keys(monkeypatch, capsys):
    import hybrid_rrt.cli.resources as res

    monkeypatch.setattr(
        res,
        "synthesize",
        lambda comp, name, **kw: synth.Resources(
            lut=100, ff=50, dsp=4, bram18=1, logic_levels=9, path_luts=5
        ),
    )
    assert main(["resources", "--arch", "core", "--nodes", "200", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["lut"] == 100 and out["dsp"] == 4
    assert not {"cores", "network", "maps", "blocks", "method"} & set(out)


def test_system_blocks_count_cores_networks_and_maps():
    system = _system(3, collision_share=2)
    blocks = synth.system_blocks(system)
    kinds = {}
    for _name, kind, count, _comp, _what in blocks:
        kinds[kind] = kinds.get(kind, 0) + count
    # cores 0 and 1 share a collision checker, core 2 has one of its own behind a one-port
    # server; the two checkers share one map memory
    assert kinds == {"cores": 3, "cordic": 1, "collision": 2, "network": 1, "maps": 1}
    assert [b[3] for b in blocks if b[1] == "cordic"] == [system.cordic_pipes[0]]
    assert [b[3] for b in blocks if b[1] == "collision"] == list(system.collision_servers)
    names = [b[0] for b in blocks]
    assert "collision2" in names and "collision1" in names and "map" in names
    assert [b[3] for b in blocks if b[0] == "network"] == [system.network]
    mark_used(system)
    own = _system(3, collision_share=1)  # a checker each: the cores read the maps
    kinds = {}
    for name, kind, count, _comp, _what in synth.system_blocks(own):
        kinds[kind] = kinds.get(kind, 0) + count
        assert name != "collision2"
    assert kinds == {"cores": 3, "cordic": 1, "network": 1, "maps": 2}  # a pair and the odd
    mark_used(own)


def test_synthesize_system_sums_blocks_times_counts(monkeypatch):
    """The summing, with each block's Yosys result replaced by figures made from its kind."""
    figures = {
        "core": synth.Resources(
            lut=1000,
            ff=500,
            carry4=10,
            dsp=4,
            bram18=1,
            bram36=1,
            logic_levels=30,
            cells={"LUT6": 9},
        ),
        "network": synth.Resources(lut=200, ff=100, bram18=3, logic_levels=12),
        "map": synth.Resources(bram18=1, logic_levels=1),
        "cordic": synth.Resources(lut=300, ff=200, logic_levels=20),
        "collision": synth.Resources(lut=150, ff=20, logic_levels=13),
    }
    seen = []

    def fake(text, top, **kw):
        assert f"module {top}(" in text
        seen.append(top)
        return figures[top.removeprefix("rrt_block_").rstrip("0123456789").split("_")[0]]

    monkeypatch.setattr(synth, "synthesize_verilog", fake)
    system = _system(3, collision_share=2)
    r = synth.synthesize_system(system)
    assert sorted(seen) == sorted(f"rrt_block_{b}" for b in r.blocks)
    assert {"rrt_block_collision2", "rrt_block_collision1"} <= set(seen)  # 2 + 1 cores
    assert r.parts["cores"].lut == 3000 and r.parts["cores"].dsp == 12
    assert r.parts["cores"].cells == {"LUT6": 27}
    assert r.parts["maps"].bram18 == 1 and r.parts["network"].lut == 200
    assert r.parts["cordic"].lut == 300  # one CORDIC shared by the 3 cores
    assert r.parts["collision"].lut == 300  # two checkers
    assert (r.total.lut, r.total.ff, r.total.bram18, r.total.bram36) == (3800, 1840, 7, 3)
    assert r.total.logic_levels == 30
    d = r.as_dict()
    assert d["parts"]["cores"]["count"] == 3 and d["parts"]["maps"]["count"] == 1
    assert d["parts"]["collision"]["count"] == 2
    assert d["total"]["bram18_equivalent"] == 13 and d["method"] == r.method


def test_accelerator_blocks_add_the_slave_and_writable_maps(monkeypatch):
    """An RrtAxiLite is its system's blocks (cores with the configuration an input, map
    memories with the load port when ``map_load``) and the slave once; summed like a system."""
    from hybrid_rrt.gateware.axi import RrtAxiLite

    sc = Scenario(map="map1", kinematics="differential", n=3, seed=1, nodes=90, capacity=32)
    acc = RrtAxiLite(sc.plan(), arch="hybrid", m=1, map_load=True, collision_share=2)
    blocks = synth.accelerator_blocks(acc)
    kinds = {}
    for _name, kind, count, _comp, _what in blocks:
        kinds[kind] = kinds.get(kind, 0) + count
    assert kinds == {"cores": 3, "cordic": 1, "collision": 2, "network": 1, "maps": 1, "slave": 1}
    maps = [comp for _, kind, _, comp, _ in blocks if kind == "maps"]
    assert all("load" in mem.signature.members for mem in maps)
    cores = [comp for _, kind, _, comp, _ in blocks if kind == "cores"]
    assert all("config" in c.signature.members and "seed" not in c.signature.members for c in cores)
    (slave,) = [comp for _, kind, _, comp, _ in blocks if kind == "slave"]
    assert "sys" in slave.signature.members and "s_axi_awaddr" in slave.signature.members

    monkeypatch.setattr(
        synth,
        "synthesize_verilog",
        lambda text, top, **kw: synth.Resources(lut=500 if top.endswith("slave") else 100, ff=1),
    )
    r = synth.synthesize_system(acc)
    assert r.parts["slave"].lut == 500 and r.total.lut == 500 + 100 * (3 + 1 + 2 + 1 + 1)
    assert "configuration an input" in r.method and "AXI4-Lite slave" in r.method
    with pytest.raises(TypeError, match=r"^System must be an RrtSystem or an RrtAxiLite, not 1$"):
        synth.synthesize_system(1)


def test_a_failed_block_leaves_no_unused_elaboratable_warning(monkeypatch):
    """A block's timeout propagates, and the system's other blocks, never elaborated, are
    still marked as meant to stay so (no UnusedElaboratable warning when collected)."""
    import gc
    import subprocess
    import warnings

    from amaranth.hdl import UnusedElaboratable

    calls = []

    def fake(text, top, **kw):
        calls.append(top)
        raise subprocess.TimeoutExpired(["yosys"], 1)

    monkeypatch.setattr(synth, "synthesize_verilog", fake)
    gc.collect()  # only this test's objects are collected below
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        system = _system(3, collision_share=2)
        with pytest.raises(subprocess.TimeoutExpired):
            synth.synthesize_system(system)
        del system
        gc.collect()
    assert len(calls) == 1  # stopped at the first block
    assert [str(w.message) for w in caught if issubclass(w.category, UnusedElaboratable)] == []


def _yosys_once(args):
    """In a worker process: synthesise one block; the fake Yosys notes each run in a file."""
    text, top = args
    return synth.synthesize_verilog(text, top).lut


def test_parallel_processes_synthesise_a_shared_block_once(tmp_path, monkeypatch):
    import multiprocessing
    import time

    monkeypatch.setenv("HYBRID_RRT_SYNTH_CACHE", str(tmp_path / "cache"))
    runs = tmp_path / "runs.txt"

    def fake_yosys(text, top, script, timeout):
        with open(runs, "a") as f:
            f.write(top + "\n")
        time.sleep(0.5)  # long enough for the other process to find the block unmade
        return synth.Resources(lut=len(text))

    monkeypatch.setattr(synth, "_run_yosys", fake_yosys)
    blocks = [("module a(); endmodule\n", "a")] * 3 + [("module bb(); endmodule\n", "bb")]
    with multiprocessing.get_context("fork").Pool(4) as pool:  # forked: the fake comes along
        luts = pool.map(_yosys_once, blocks)
    assert luts == [22] * 3 + [23]
    assert sorted(runs.read_text().split()) == ["a", "bb"]  # one Yosys run per distinct block
    assert not list((tmp_path / "cache").glob("*.tmp"))  # every result moved into place whole


class _Memories(wiring.Component):
    """A 1,024-word RAM initialised to zeros (as Amaranth gives every memory) and a 16-word
    ROM with other values, both read synchronously: Yosys maps the RAM to block RAM."""

    def __init__(self):
        super().__init__(
            {
                "addr": In(10),
                "w_en": In(1),
                "w_data": In(18),
                "r_data": Out(18),
                "rom": Out(18),
            }
        )

    def elaborate(self, platform):
        m = Module()
        m.submodules.ram = ram = Memory(shape=18, depth=1024, init=[])
        m.submodules.rom = rom = Memory(shape=18, depth=16, init=[3 * i + 1 for i in range(16)])
        w, r, q = ram.write_port(), ram.read_port(), rom.read_port()
        m.d.comb += [w.addr.eq(self.addr), w.en.eq(self.w_en), w.data.eq(self.w_data)]
        m.d.comb += [r.addr.eq(self.addr), self.r_data.eq(r.data)]
        m.d.comb += [q.addr.eq(self.addr[:4]), self.rom.eq(q.data)]
        return m


def test_zero_inits_dropped_leaves_out_only_all_zero_memory_initialisers():
    text = emit_verilog(_Memories(), "mems")
    dropped = synth.zero_inits_dropped(text)
    assert text.count("initial begin") == 2 and dropped.count("initial begin") == 1
    assert "ram[1023] = 18'h00000;" in text and "ram[1023]" not in dropped
    assert all(f" [{i}] = 18'h{3 * i + 1:05x};" in dropped for i in range(16))  # the ROM's
    # nothing else differs: the dropped text is the original with one block cut out
    start = text.index("  initial begin\n    ram[0]")
    end = text.index("  end\n", start) + len("  end\n")
    assert dropped == text[:start] + text[end:]


def test_zero_inits_dropped_gives_yosys_the_same_figures():
    """The same resources with and without the zeros on this small design (Yosys run on each
    text, no cache); on a core, ABC's LUT count moves by a few per cent (zero_inits_dropped)."""
    text = emit_verilog(_Memories(), "mems")
    script = synth._script("mems")
    whole = synth._run_yosys(text, "mems", script, 600)
    dropped = synth._run_yosys(synth.zero_inits_dropped(text), "mems", script, 600)
    assert whole.as_dict() == dropped.as_dict()
    assert whole.bram18_equivalent >= 1 and whole.lut > 0  # the RAM in block RAM, the ROM in LUTs

"""The manifest describes the real Verilog, and the CLI builds what the library builds.

* every port the manifest lists is a port of the emitted top module, with its direction and
  width, and the other way round (array members are flattened as Amaranth's Verilog flattens
  them: ``seeds__0`` .. ``seeds__3``);
* one function picks a hybrid's combinatorial cores (``planning.combinatorial_cores``): the
  library's ``RrtSystem`` default, ``generate``, the benchmarks and the Zedboard build agree;
* ``hybrid-rrt generate`` writes the same system as the README's Python example: the same
  Verilog, byte for byte, and the same manifest.
"""

import json
import re

import pytest

import hybrid_rrt as hr
from conftest import REPO
from hybrid_rrt.cli import main
from hybrid_rrt.design import make_design, manifest, port_list
from hybrid_rrt.planning import combinatorial_cores, resolve_m
from hybrid_rrt.sim import emit_verilog

_DECL = re.compile(
    r"^\s*(input|output)\s+(?:wire\s+|reg\s+)?(?:signed\s+)?"
    r"(?:\[(\d+):0\]\s+)?\\?([A-Za-z_][\w$]*)\s*;",
    re.M,
)


def verilog_ports(text, name):
    """``{port: (direction, width)}`` of module ``name`` in Verilog ``text``."""
    start = text.index(f"module {name}(")
    body = text[start : text.index("endmodule", start)]
    return {p: (d, int(msb) + 1 if msb else 1) for d, msb, p in _DECL.findall(body)}


def manifest_ports(comp):
    return {p["name"]: (p["direction"], p["width"]) for p in port_list(comp)}


@pytest.mark.parametrize(
    "arch,runtime",
    [("core", None), ("hierarchical", "seeds"), ("combinatorial", "all"), ("hybrid", "seeds")],
)
def test_manifest_ports_are_the_verilog_ports(arch, runtime):
    sc = hr.Scenario(map="map1", kinematics="differential", n=4 if arch != "core" else 1, nodes=200)
    if arch == "core":
        comp, name, _ = make_design("core", sc)
    else:
        comp = hr.RrtSystem(
            sc.plan(), arch=arch, m=1 if arch == "hybrid" else None, runtime_config=runtime
        )
        name = f"rrt_{arch}"
    ports = verilog_ports(emit_verilog(comp, name), name)
    assert manifest_ports(comp) == ports
    if arch == "hierarchical":
        assert {f"seeds__{k}" for k in range(4)} <= set(ports) and "seeds" not in ports
    if arch == "combinatorial":
        from hybrid_rrt.gateware.core import config_layout

        assert ports["config__3"] == ("input", config_layout(sc.plan().kinematics).size)


def test_one_function_picks_the_combinatorial_cores():
    """Map 1, N = 4, M = 1: the tagging picks core 1 (not the first core); the library default,
    an explicit call and M = 0 / N agree."""
    plan = hr.Scenario(map="map1", kinematics="differential", n=4, nodes=400).plan()
    assert combinatorial_cores(plan, 1) == (1,)
    assert hr.RrtSystem(plan, arch="hybrid", m=1).comb_cores == (1,)
    assert combinatorial_cores(plan, 0) == () and combinatorial_cores(plan, 4) == (0, 1, 2, 3)
    t = hr.tag_cores(
        plan.grid, [tuple(v >> 8 for v in c.kinematics.position(c.start)) for c in plan.configs], 2
    )
    assert combinatorial_cores(plan, 2) == tuple(sorted(t.combinatorial))
    with pytest.raises(
        ValueError,
        match=re.escape("Number of combinatorial cores must be an integer from 0 to 4, not 5"),
    ):
        combinatorial_cores(plan, 5)


def test_library_accepts_m_auto_like_the_cli():
    plan = hr.Scenario(map="map1", kinematics="differential", n=16, nodes=800).plan()
    sys_auto = hr.RrtSystem(plan, arch="hybrid", m="auto", power_budget=10.0)
    m = hr.solve_m(16, 10.0).m
    assert len(sys_auto.comb_cores) == m == resolve_m(16, "auto", 10.0)
    assert sys_auto.comb_cores == combinatorial_cores(plan, m)
    with pytest.raises(
        ValueError, match=re.escape("M must be an integer from 0 to 16 or 'auto', not 'many'")
    ):
        resolve_m(16, "many")
    with pytest.raises(ValueError, match=re.escape("M must be an integer from 0 to 16, not 17")):
        resolve_m(16, 17)
    with pytest.raises(TypeError, match=re.escape("M must be an integer, not 2.5")):
        resolve_m(16, 2.5)


def test_generate_writes_the_readme_system(tmp_path, capsys):
    """The README's example system and ``hybrid-rrt generate`` with the options the README
    names: the same Verilog and the same manifest."""
    readme = (REPO / "README.md").read_text()
    command = "hybrid-rrt generate --arch hybrid --n 4 --m 1 --nodes 400 --out build/"
    assert command in readme
    assert 'hr.Scenario(map="map1", kinematics="differential", n=4, nodes=400).plan()' in readme
    assert 'hr.RrtSystem(plan, arch="hybrid", m=1)' in readme

    sc = hr.Scenario(map="map1", kinematics="differential", n=4, nodes=400)
    plan = sc.plan()
    system = hr.RrtSystem(plan, arch="hybrid", m=1)

    argv = command.split()[1:]
    argv[argv.index("--out") + 1] = str(tmp_path)
    assert main(argv + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (tmp_path / "rrt_hybrid.v").read_text() == emit_verilog(system, "rrt_hybrid")
    got = json.loads((tmp_path / "rrt_hybrid.json").read_text())
    want = json.loads(json.dumps(manifest(system, "rrt_hybrid", plan, "hybrid", sc)))
    assert {k: got[k] for k in want} == want
    assert got["combinatorial_cores"] == list(system.comb_cores) == [1]
    assert out["m"] == got["m"] == 1

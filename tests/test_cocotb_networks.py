"""Write networks with synthetic producers, and whole systems, in Verilator and Icarus.

The system test runs each design in both simulators within one test and compares their cycle
counts: cycle-accurate simulators of the same Verilog must agree exactly.
"""

import pytest

from hybrid_rrt import sim
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.sim.hdl import network_build, system_build

NETWORKS = {
    "hierarchical-5": (5, ()),
    "combinatorial-6": (6, tuple(range(6))),
    "hybrid-7-m3": (7, (1, 4, 6)),
}


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("name", list(NETWORKS))
@pytest.mark.parametrize("target", [10_000, 150])
def test_network_synthetic_producers(simulator, name, target):
    sim.require(simulator)
    n, comb = NETWORKS[name]
    b, net = network_build(n, comb, sim=simulator, depth=512, fifo_depth=4)
    per = 60
    res = sim.run(
        b,
        "hybrid_rrt.sim.tb_network",
        args={
            "n": n,
            "ports": net.ports,
            "tree": len(comb) < n,
            "target": target,
            "per_producer": per,
            "seed": n,
        },
    )
    want = min(target, n * per)
    assert res.output["count"] == want
    assert sum(res.output["per_producer"]) == want
    assert min(res.output["per_producer"]) > 0
    assert sum(res.output["monitored"]) == want and min(res.output["monitored"]) > 0
    if target < n * per:  # the roadmap fills with offers standing, which a network without a
        assert res.output["standing"]  # tree must refuse (tb_network checks it)
        if len(comb) == n:
            assert res.output["late"] == []


SYSTEMS = [("hierarchical", None), ("combinatorial", None), ("hybrid", "half")]


def _run_in_both_simulators(sc, build, inspect=lambda system: None, runs=1):
    """Build (``build(plan, simulator)`` -> ``(Build, RrtSystem)``) and run ``sc`` in Verilator
    and Icarus; each run's roadmap must match the model with every core contributing and its
    ``sc.nodes`` records, and the two cycle counts must agree exactly. ``inspect(system)``
    asserts on each built system. ``runs`` above 1: that many runs one after the other, each
    started once the last is done and without a reset, every later one the same as the first
    (cycles, records per core, a matching roadmap). Returns the outputs by simulator."""
    for simulator in sim.SIMULATORS:
        sim.require(simulator)  # in CI a missing simulator fails the test
    plan = sc.plan()
    outs = {}
    for simulator in sim.SIMULATORS:
        b, system = build(plan, simulator)
        inspect(system)
        res = sim.run(
            b,
            "hybrid_rrt.sim.tb_system",
            args={
                "scenario": sc.to_dict(),
                "target": sc.nodes,
                "record_widths": system.record_widths,
                "runs": runs,
            },
        )
        out = res.output
        assert out["match"] and out["nodes"] == sc.nodes and out["cycles"] > 0, simulator
        later = out.pop("later", [])
        assert len(later) == runs - 1
        for k, again in enumerate(later, 2):
            assert again == out, f"{simulator}: run {k} differs from run 1: {again} {out}"
        assert sum(out["nodes_per_core"]) == sc.nodes and min(out["nodes_per_core"]) > 0
        outs[simulator] = out
    cycles = {k: out["cycles"] for k, out in outs.items()}
    assert cycles["verilator"] == cycles["icarus"], (
        f"Verilator and Icarus disagree on the cycle count: {cycles}"
    )
    return outs


@pytest.mark.sim
@pytest.mark.parametrize("n,target", [(4, 200), (16, 200)])
@pytest.mark.parametrize("arch,m", SYSTEMS)
def test_system_roadmap_matches_model_in_both_simulators(arch, m, n, target):
    m = n // 4 if m == "half" else m
    sc = Scenario(
        map="map1",
        kinematics="differential",
        n=n,
        seed=4,
        nodes=target,
        capacity=128 if n == 4 else 64,
    )
    _run_in_both_simulators(sc, lambda plan, s: system_build(plan, arch, sim=s, m=m))


@pytest.mark.sim
@pytest.mark.parametrize("arch,m", SYSTEMS)
def test_a_start_after_a_run_repeats_it_without_a_reset(arch, m):
    """``start`` again once ``done`` (no reset, as BTNC or CONTROL.START after a run): the
    system flushes what the last run left (records the full roadmap refused, in the cores'
    outputs and the tree's FIFOs; cores still extending), settles and runs again: the same
    records and cycles, three runs in a row. Without the flush the second run's roadmap
    starts with the first run's leftovers and does not match (measured on all three)."""
    m = 1 if m == "half" else m  # the builds of the N = 4 roadmap test above
    sc = Scenario(map="map1", kinematics="differential", n=4, seed=4, nodes=200, capacity=128)
    _run_in_both_simulators(sc, lambda plan, s: system_build(plan, arch, sim=s, m=m), runs=3)


@pytest.mark.sim
def test_3d_system_mixing_a_shared_and_an_own_cordic_matches_model():
    """Fixed-wing (four CORDIC operations per extension, the 3-D datapath): three cores share a
    pipelined CORDIC and the fourth has its own iterative one (``cordic_share=3``), bit-exact
    with the model and cycle-exact between the simulators."""
    sc = Scenario(map="map1-3d", kinematics="fixedwing", n=4, seed=2, nodes=160, capacity=64)

    def inspect(system):
        assert system.cordic_clusters == ((0, 1, 2), (3,))
        assert [p is None for p in system.cordic_pipes] == [False, True]

    _run_in_both_simulators(
        sc, lambda plan, s: system_build(plan, "hybrid", sim=s, m=1, cordic_share=3), inspect
    )


@pytest.mark.sim
@pytest.mark.parametrize("share", [1, 3])
def test_system_with_other_collision_shares_matches_model(share):
    """Five cores with a collision checker each (``collision_share=1``: each reads its map
    copy's port), or sharing one between three and one between two (``collision_share=3``: a
    3-way round robin; the two checkers share one map memory), bit-exact with the model and
    cycle-exact between the simulators."""
    sc = Scenario(map="map1", kinematics="differential", n=5, seed=3, nodes=200, capacity=64)

    def inspect(system):
        if share == 1:
            assert system.collision_servers == () and len(system.map_users) == 5
        else:
            assert system.collision_groups == ((0, 1, 2), (3, 4))
            assert [s.ports for s in system.collision_servers] == [3, 2]

    _run_in_both_simulators(
        sc,
        lambda plan, s: system_build(plan, "hierarchical", sim=s, collision_share=share),
        inspect,
    )


SOAK = {"n": 16, "m": 4, "seed": 7, "stall": 24, "depth": 256, "chunk": 2_000, "opt": "fast-build"}


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
@pytest.mark.parametrize("network", ["hierarchical", "combinatorial", "hybrid"])
def test_soak_scoreboard_is_exact(simulator, network):
    """The soak's code path (bench soak) at CI size: each N = 16 network (the hybrid at M = 4)
    delivers 10^4 records exactly once and in order under idle gaps, target stalls and roadmap
    restarts, with the stream rule held on every roadmap input."""
    from hybrid_rrt.bench.soak import soak

    sim.require(simulator)
    good = soak(
        network,
        records=10_000,
        sim=simulator,
        **{**SOAK, "m": SOAK["m"] if network == "hybrid" else None},
    )
    assert good["ok"], {k: v for k, v in good.items() if k != "per_core"}
    assert good["records"] == good["sent"] == 10_000 and good["fills"] >= 30
    assert good["lost"] == good["duplicated"] == good["reordered"] == 0
    assert good["misrouted"] == good["stream_rule_errors"] == 0 and good["stall_cycles"] > 0
    assert [c["in_order"] for c in good["per_core"]] == [625] * 16


@pytest.mark.sim
def test_soak_scoreboard_catches_each_mutant():
    """The same harness (hybrid N = 16, M = 4, 2,000 records) with each mutant: a dropped
    record, a duplicated one and a producer that changes its payload while waiting are each
    caught, so the zero counts above can fail. The mutants and the scoreboard are the
    harness's own logic (hybrid_rrt.sim.soak), not the network's; the exact runs above run that
    harness in both simulators, so Verilator alone runs the mutants."""
    from hybrid_rrt.bench.soak import soak

    sim.require("verilator")
    kw = {"records": 2_000, "sim": "verilator", **SOAK}
    dropped = soak("hybrid", mutant=1, **kw)
    assert not dropped["ok"] and dropped["lost"] == 1 and dropped["per_core"][0]["lost"] == 1
    assert dropped["duplicated"] == 0
    twice = soak("hybrid", mutant=2, **kw)
    assert not twice["ok"] and twice["duplicated"] == 1 and twice["lost"] == 0
    assert twice["per_core"][0]["duplicated"] == 1
    changed = soak("hybrid", mutant=3, **kw)
    assert not changed["ok"] and changed["stream_rule_errors"] > 0


@pytest.mark.sim
@pytest.mark.parametrize("simulator", sim.SIMULATORS)
def test_soak_catches_a_broken_network(simulator):
    """A design-side mutant: the hierarchical network built with the POLL that acknowledges
    both children on a collision (the formal tests' DroppingPoll) loses records, and the soak
    says so."""
    from unittest import mock

    from test_formal_poll import DroppingPoll

    from hybrid_rrt.bench.soak import soak
    from hybrid_rrt.gateware import hierarchy

    sim.require(simulator)
    with mock.patch.object(hierarchy, "Poll", DroppingPoll):
        broken = soak("hierarchical", records=2_000, sim=simulator, **{**SOAK, "m": None})
    assert not broken["ok"] and broken["lost"] > 0 and broken["records"] < broken["sent"]


@pytest.mark.sim
@pytest.mark.parametrize(
    "network,ports", [("hierarchical", 1), ("combinatorial", 16), ("hybrid", SOAK["m"] + 1)]
)
def test_saturation_throughput_is_one_record_per_roadmap_port_and_cycle(network, ports):
    """Every producer offers a record in every cycle, no stall (``bench soak --saturate
    --stall 0``): the roadmap takes one record per port and cycle, so the combinatorial network
    accepts N records per cycle, the hybrid M + 1 (its M inputs and the tree's root), the tree
    alone 1, less only the cycles each restart of the 256-record roadmap costs (at most 8);
    and still every record exactly once, in order."""
    from hybrid_rrt.bench.soak import soak

    sim.require("verilator")
    kw = {**SOAK, "stall": 0, "m": SOAK["m"] if network == "hybrid" else None}
    out = soak(network, records=8_000, sim="verilator", saturate=True, **kw)
    assert out["ok"] and out["records"] == 8_000 and out["stall_cycles"] == 0
    # while every core sends: a fill of 256 records takes 256 / ports cycles and each restart
    # a few more (measured: 0.981 records per cycle for the tree, 12.195 for 16 ports, i.e. 5
    # cycles per restart; 4.44 for the hybrid's 5, 6.5 cycles)
    fill = SOAK["depth"] / ports
    rate = out["busy_records_per_cycle"]
    assert ports * fill / (fill + 8) <= rate <= ports, rate
    assert out["busy_cycles"] > 400

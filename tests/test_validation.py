"""Parameter validation: one helper (:func:`hybrid_rrt.checks.check_int`), one convention.

A wrong type raises :class:`TypeError` ("X must be an integer, not 1.5"), a wrong value
:class:`ValueError` (or :class:`~hybrid_rrt.maps.MapError` for map arguments) naming the range;
:class:`bool` is never an integer. Every message is checked in full. Components are only
constructed, never elaborated.
"""

import ast
import re
from pathlib import Path

import numpy as np
import pytest
from amaranth import unsigned

import hybrid_rrt.checks
from hybrid_rrt.checks import check_int, int_range_text
from hybrid_rrt.fixed import QFormat
from hybrid_rrt.gateware.arbiter import WriteArbiter
from hybrid_rrt.gateware.axi import RegisterMap
from hybrid_rrt.gateware.boxtree import BoxTreeUnit
from hybrid_rrt.gateware.collision import CollisionChecker
from hybrid_rrt.gateware.core import RrtCore
from hybrid_rrt.gateware.cordic import CordicUnit
from hybrid_rrt.gateware.hierarchy import HierarchicalNetwork, tree_shape
from hybrid_rrt.gateware.mapmem import MapMemory
from hybrid_rrt.gateware.poll import Poll
from hybrid_rrt.gateware.roadmap import BankedMemory, Roadmap
from hybrid_rrt.gateware.sampler import Sampler as SamplerUnit
from hybrid_rrt.gateware.serial_mul import SerialMultiplier
from hybrid_rrt.gateware.stream_fifo import StreamFifo
from hybrid_rrt.gateware.system import RrtSystem, WriteNetwork
from hybrid_rrt.maps import MapError, builtin_map
from hybrid_rrt.maps.starts import kmeans_starts
from hybrid_rrt.model import explore, make_kinematics, plan_exploration
from hybrid_rrt.model.cordic import Cordic
from hybrid_rrt.model.lfsr import Lfsr
from hybrid_rrt.model.nearest import BoxGrid, BoxTree
from hybrid_rrt.model.sampler import Region, Sampler
from hybrid_rrt.planning import (
    DEFAULT_POWER_BUDGET,
    combinatorial_cores,
    objective,
    resolve_m,
    solve_m,
    tag_cores,
)
from hybrid_rrt.power import estimate_power
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.zedboard import ZedboardDesign
from hybrid_rrt.zedboard.top import ZedboardTop

SHAPE = unsigned(8)
SMALL = Scenario(map="map1", kinematics="differential", n=4, seed=2, nodes=120, capacity=64)


@pytest.fixture(scope="module")
def plan():
    return SMALL.plan()


def raises(exc, message):
    """``pytest.raises`` matching the whole message."""
    return pytest.raises(exc, match="^" + re.escape(message) + "$")


# --- the helper ---------------------------------------------------------------------------------


def test_check_int_returns_a_python_int():
    assert check_int(5, "Depth") == 5
    assert check_int(0, "Depth", lo=0, hi=0) == 0
    v = check_int(np.int64(7), "Depth", lo=1, hi=7)
    assert v == 7 and type(v) is int  # NumPy scalars never leak on


@pytest.mark.parametrize(
    "value, shown",
    [
        (1.5, "1.5"),
        (2.0, "2.0"),
        ("3", "'3'"),
        (None, "None"),
        (True, "True"),
        (False, "False"),
        ([1], "[1]"),
    ],
)
def test_check_int_type_errors(value, shown):
    with raises(TypeError, f"Depth must be an integer, not {shown}"):
        check_int(value, "Depth", lo=1)


@pytest.mark.parametrize(
    "lo, hi, value, message",
    [
        (0, None, -1, "Depth must be a non-negative integer, not -1"),
        (1, None, 0, "Depth must be a positive integer, not 0"),
        (2, None, 1, "Depth must be an integer of at least 2, not 1"),
        (-4, None, -5, "Depth must be an integer of at least -4, not -5"),
        (None, 7, 8, "Depth must be an integer of at most 7, not 8"),
        (1, 30, 31, "Depth must be an integer from 1 to 30, not 31"),
        (1, 30, 0, "Depth must be an integer from 1 to 30, not 0"),
        (1, 30, np.int32(40), "Depth must be an integer from 1 to 30, not 40"),
    ],
)
def test_check_int_range_errors(lo, hi, value, message):
    with raises(ValueError, message):
        check_int(value, "Depth", lo=lo, hi=hi)


def test_check_int_error_class():
    with raises(MapError, "Levels must be an integer from 1 to 512, not 0"):
        check_int(0, "Levels", lo=1, hi=512, error=MapError)
    with raises(TypeError, "Levels must be an integer, not 0.5"):  # a type error stays one
        check_int(0.5, "Levels", lo=1, hi=512, error=MapError)


def test_int_range_text():
    assert int_range_text() == "an integer"
    assert int_range_text(0) == "a non-negative integer"
    assert int_range_text(1) == "a positive integer"
    assert int_range_text(3) == "an integer of at least 3"
    assert int_range_text(hi=9) == "an integer of at most 9"
    assert int_range_text(8, 17) == "an integer from 8 to 17"


def test_checks_is_a_bottom_layer():
    tree = ast.parse(Path(hybrid_rrt.checks.__file__).read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, "checks.py must not import from hybrid_rrt"
            imported.add(node.module)
    assert imported == {"numbers"}


def test_no_inline_integer_checks_left():
    """The inline pattern the helper replaced is gone from the layers it serves."""
    src = Path(hybrid_rrt.checks.__file__).parent
    pattern = re.compile(
        r"isinstance\((\w+), bool\) or not isinstance\(\1, "
        r"(int\b|\(int, np\.integer\)|numbers\.Integral)"
    )
    files = [
        f
        for sub in ("model", "gateware", "maps", "zedboard", "planning", "power", "bench")
        for f in sorted((src / sub).glob("*.py"))
    ]
    files += [src / "fixed.py"]
    # Not parameter checks of one integer: raw Q-format values ("must be a raw integer") and
    # the M of a hybrid, an integer or "auto".
    allowed = {"fixed.py", "model/kinematics.py", "gateware/system.py", "planning/solver.py"}
    found = {f.relative_to(src).as_posix() for f in files if pattern.search(f.read_text())}
    assert found <= allowed


# --- write network ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, exc, message",
    [
        ({"depths": ()}, ValueError, "Bank depths must name at least one bank, not ()"),
        ({"depths": (4, 0)}, ValueError, "Bank depth must be a positive integer, not 0"),
        ({"depths": (4, -5)}, ValueError, "Bank depth must be a positive integer, not -5"),
        ({"depths": (4, 1.5)}, TypeError, "Bank depth must be an integer, not 1.5"),
        ({"depths": (True,)}, TypeError, "Bank depth must be an integer, not True"),
        ({"depths": 16}, TypeError, "Bank depths must be a sequence of integers, not 16"),
        ({"depths": "16"}, TypeError, "Bank depths must be a sequence of integers, not '16'"),
        ({"depths": (4, 4), "depth": 0}, ValueError, "Depth must be a positive integer, not 0"),
        ({"depths": (4, 4), "depth": "8"}, TypeError, "Depth must be an integer, not '8'"),
    ],
)
def test_banked_memory(kwargs, exc, message):
    with raises(exc, message):
        BankedMemory(SHAPE, **kwargs)


def test_banked_memory_accepts_numpy_integers():
    mem = BankedMemory(SHAPE, depths=[np.int64(10), np.int64(3)])
    assert (mem.depths, mem.depth) == ((10, 3), 13)


def test_roadmap_and_arbiter():
    with raises(ValueError, "Counter bits must be a positive integer, not 0"):
        Roadmap(SHAPE, ports=2, depth=16, count_bits=0)
    with raises(TypeError, "Counter bits must be an integer, not 16.0"):
        Roadmap(SHAPE, ports=2, depth=16, count_bits=16.0)
    with raises(ValueError, "Ports must be a positive integer, not 0"):
        Roadmap(SHAPE, ports=0, depth=16)
    with raises(ValueError, "Depth must be a positive integer, not -5"):
        Roadmap(SHAPE, ports=2, depth=-5)
    with raises(ValueError, "3 port depths given for 2 ports"):
        Roadmap(SHAPE, ports=2, depth=16, port_depths=[1, 2, 3])
    with raises(ValueError, "Requesters must be an integer from 1 to 256, not 0"):
        WriteArbiter(0)
    with raises(ValueError, "Requesters must be an integer from 1 to 256, not 257"):
        WriteArbiter(257)
    with raises(TypeError, "Requesters must be an integer, not True"):
        WriteArbiter(True)
    with raises(ValueError, "Counter bits must be a positive integer, not -1"):
        WriteArbiter(4, count_bits=-1)


def test_poll_fifo_and_hierarchy():
    with raises(TypeError, "Object 'x' cannot be converted to an Amaranth shape"):
        Poll("x")  # Amaranth's own check of the shape
    with raises(ValueError, "Depth must be a positive integer, not 0"):
        StreamFifo(SHAPE, 0)
    with raises(TypeError, "Depth must be an integer, not 2.5"):
        StreamFifo(SHAPE, 2.5)
    assert StreamFifo(SHAPE, np.int16(4)).depth == 4
    with raises(ValueError, "Number of inputs must be a positive integer, not 0"):
        tree_shape(0)
    with raises(TypeError, "Number of inputs must be an integer, not 2.0"):
        tree_shape(2.0)
    with raises(TypeError, "Number of inputs must be an integer, not True"):
        HierarchicalNetwork(SHAPE, True)
    with raises(ValueError, "FIFO depth must be a positive integer, not 0"):
        HierarchicalNetwork(SHAPE, 4, fifo_depth=0)
    with raises(TypeError, "FIFO depth must be an integer, not '16'"):
        HierarchicalNetwork(SHAPE, 4, fifo_depth="16")


def test_write_network():
    with raises(ValueError, "Number of inputs must be a positive integer, not 0"):
        WriteNetwork(SHAPE, 0, depth=16)
    with raises(TypeError, "Number of inputs must be an integer, not 4.0"):
        WriteNetwork(SHAPE, 4.0, depth=16)
    with raises(ValueError, "FIFO depth must be a positive integer, not 0"):
        WriteNetwork(SHAPE, 4, depth=16, fifo_depth=0)  # checked even without a tree
    with raises(TypeError, "Combinatorial input must be an integer, not 'a'"):
        WriteNetwork(SHAPE, 4, comb=["a"], depth=16)
    with raises(ValueError, "Combinatorial inputs must be distinct indices below 4, not (1, 4)"):
        WriteNetwork(SHAPE, 4, comb=[4, 1], depth=16)
    with raises(ValueError, "Depth must be a positive integer, not 0"):
        WriteNetwork(SHAPE, 4, depth=0)
    with raises(ValueError, "3 input depths given for 4 inputs"):
        WriteNetwork(SHAPE, 4, depth=16, input_depths=[4, 4, 4])
    with raises(ValueError, "Input depth must be a positive integer, not 0"):
        WriteNetwork(SHAPE, 2, depth=16, input_depths=[4, 0])
    # a combinatorial input's bank holds what it can deliver, the tree's bank the rest's sum
    net = WriteNetwork(SHAPE, 4, comb=[2], depth=16, input_depths=[3, 4, 5, 6])
    assert net.roadmap.memory.depths == (5, 13)


# --- cores and systems --------------------------------------------------------------------------


def _core(plan, **kwargs):
    cfg = plan.configs[0]
    args = {"capacity": 64, "boxes": cfg.boxes}
    args.update(kwargs)
    return RrtCore(plan.kinematics, cfg.grid, **args)


@pytest.mark.parametrize(
    "kwargs, exc, message",
    [
        ({"core_id": 1.5}, TypeError, "Core id must be an integer, not 1.5"),
        ({"core_id": True}, TypeError, "Core id must be an integer, not True"),
        ({"core_id": -1}, ValueError, "Core id must be an integer from 0 to 255, not -1"),
        ({"core_id": 256}, ValueError, "Core id must be an integer from 0 to 255, not 256"),
        ({"core_id": 5, "core_bits": 2}, ValueError, "Core id 5 does not fit 2 bits"),
        ({"core_bits": 0}, ValueError, "Core bits must be a positive integer, not 0"),
        ({"core_bits": 2.0}, TypeError, "Core bits must be an integer, not 2.0"),
        ({"capacity": 0}, ValueError, "Capacity must be an integer from 1 to 65536, not 0"),
        ({"capacity": 64.0}, TypeError, "Capacity must be an integer, not 64.0"),
        ({"unroll": 1.0}, TypeError, "Unroll must be an integer, not 1.0"),
        ({"unroll": 3}, ValueError, "Unroll must be 1 or 2, not 3"),
    ],
)
def test_rrt_core(plan, kwargs, exc, message):
    with raises(exc, message):
        _core(plan, **kwargs)


def test_rrt_core_types(plan):
    cfg = plan.configs[0]
    with raises(TypeError, "Kinematics must be a Kinematics, not 'differential'"):
        RrtCore("differential", cfg.grid, capacity=64, boxes=cfg.boxes)
    with raises(TypeError, "Map must be an OccupancyGrid, not 'map1'"):
        RrtCore(plan.kinematics, "map1", capacity=64, boxes=cfg.boxes)
    core = _core(plan, core_id=np.int64(3))
    assert core.core_bits == 2


@pytest.mark.parametrize(
    "kwargs, exc, message",
    [
        ({"depth": 0}, ValueError, "Depth must be a positive integer, not 0"),
        ({"depth": -1}, ValueError, "Depth must be a positive integer, not -1"),
        ({"depth": 100.0}, TypeError, "Depth must be an integer, not 100.0"),
        ({"depth": True}, TypeError, "Depth must be an integer, not True"),
        ({"fifo_depth": 0}, ValueError, "FIFO depth must be a positive integer, not 0"),
        ({"fifo_depth": None}, TypeError, "FIFO depth must be an integer, not None"),
        ({"unroll": 0.5}, TypeError, "Unroll must be an integer, not 0.5"),
    ],
)
def test_rrt_system(plan, kwargs, exc, message):
    with raises(exc, message):
        RrtSystem(plan, arch="hierarchical", **kwargs)


def test_rrt_system_depth(plan):
    assert RrtSystem(plan, arch="hierarchical").depth == 256  # default: the cores' sum
    assert RrtSystem(plan, arch="hierarchical", depth=100).depth == 100


def test_rrt_system_m_auto(plan):
    """``m="auto"`` is what ``--m auto`` is: the planner's M under the power budget."""
    assert DEFAULT_POWER_BUDGET == 25.0
    auto = RrtSystem(plan, arch="hybrid", m="auto")
    m = resolve_m(plan.n, "auto")
    assert m == solve_m(plan.n, 25.0).m
    assert auto.comb_cores == combinatorial_cores(plan, m)
    for budget, m in ((5.0, 1), (5.5, 2)):
        assert solve_m(plan.n, budget).m == m
        system = RrtSystem(plan, arch="hybrid", m="auto", power_budget=budget)
        assert system.comb_cores == combinatorial_cores(plan, m)
    with raises(
        ValueError,
        "No M from 1 to 4 meets the power budget of 1.5 W: the smallest "
        "achievable P_total is 4.8709 W, at M=1",
    ):
        RrtSystem(plan, arch="hybrid", m="auto", power_budget=1.5)
    with raises(ValueError, "M must be an integer from 0 to 4 or 'auto', not 'many'"):
        RrtSystem(plan, arch="hybrid", m="many")
    with raises(ValueError, "Power budget must be a positive finite number of watts, not -1"):
        RrtSystem(plan, arch="hybrid", m="auto", power_budget=-1)


def test_axi_register_map():
    k = make_kinematics("differential")
    with raises(TypeError, "Cores must be an integer, not 1.5"):
        RegisterMap(k, n=1.5, depth=10, index_bits=4, core_bits=1, coord_bits=15)
    with raises(ValueError, "Index bits must be a positive integer, not 0"):
        RegisterMap(k, n=1, depth=10, index_bits=0, core_bits=1, coord_bits=15)
    with raises(TypeError, "Core bits must be an integer, not None"):
        RegisterMap(k, n=1, depth=10, index_bits=4, core_bits=None, coord_bits=15)
    with raises(ValueError, "Coordinate bits must be an integer from 1 to 32, not 33"):
        RegisterMap(k, n=1, depth=10, index_bits=4, core_bits=1, coord_bits=33)
    regs = RegisterMap(k, n=4, depth=200, index_bits=6, core_bits=2, coord_bits=15)
    with raises(TypeError, "Core must be an integer, not 1.0"):
        regs.config_address(1.0, "seed")
    with raises(TypeError, "Record index must be an integer, not '3'"):
        regs.record_address("3", "core")


def test_other_units(plan):
    k = plan.kinematics
    boxes = plan.configs[0].boxes
    with raises(ValueError, "Capacity must be an integer from 1 to 65536, not 65537"):
        BoxTreeUnit(k, boxes=boxes, capacity=65537, coord_bits=12)
    with raises(TypeError, "Coordinate bits must be an integer, not 12.0"):
        BoxTreeUnit(k, boxes=boxes, capacity=64, coord_bits=12.0)
    with raises(ValueError, "Coordinate bits must be an integer from 8 to 17, not 18"):
        BoxTreeUnit(k, boxes=boxes, capacity=64, coord_bits=18)
    with raises(TypeError, "Input bits must be an integer, not 8.0"):
        CordicUnit(Cordic(), input_bits=8.0)
    with raises(ValueError, "Input bits must be an integer from 1 to 18, not 0"):
        CordicUnit(Cordic(), input_bits=0)
    with raises(TypeError, "Unroll must be an integer, not True"):
        CordicUnit(Cordic(), unroll=True)
    with raises(ValueError, "A width must be a positive integer, not 0"):
        SerialMultiplier(0, 8)
    with raises(TypeError, "B width must be an integer, not 8.0"):
        SerialMultiplier(8, 8.0)
    with raises(ValueError, "Step bits must be a positive integer, not 0"):
        CollisionChecker((16, 16), step_bits=0)
    with raises(TypeError, "Map size must be an integer, not 16.5"):
        CollisionChecker((16, 16.5))
    with raises(TypeError, "Dims must be an integer, not 2.0"):
        SamplerUnit(2.0)
    with raises(ValueError, "Coordinate bits must be an integer from 8 to 17, not 7"):
        SamplerUnit(2, coord_bits=7)
    with raises(TypeError, "Ports must be an integer, not 1.0"):
        MapMemory(plan.grid, ports=1.0)
    with raises(ValueError, "Ports must be 1 or 2 (a block RAM has two), not 3"):
        MapMemory(plan.grid, ports=3)


def test_zedboard():
    with raises(TypeError, "Address bits must be an integer, not 14.0"):
        ZedboardTop(14.0)
    with raises(ValueError, "Heartbeat bits must be an integer from 1 to 64, not 65"):
        ZedboardTop(14, heartbeat_bits=65)
    with raises(TypeError, "Base address must be an integer, not '0x40000000'"):
        ZedboardDesign(scenario=SMALL, base_address="0x40000000")
    with raises(
        ValueError,
        "Base address must be a 4 KiB-aligned address in M_AXI_GP0's "
        "range 0x40000000 to 0x7FFFFFFF, not 1073741825",
    ):
        ZedboardDesign(scenario=SMALL, base_address=0x4000_0001)


# --- golden model, maps, planning, power --------------------------------------------------------


def test_model(plan):
    cfg = plan.configs[0]
    with raises(TypeError, "Core id must be an integer, not 1.5"):
        cfg.replace(core_id=1.5)
    with raises(ValueError, "Core id must be an integer from 0 to 255, not 256"):
        cfg.replace(core_id=256)
    with raises(TypeError, "Capacity must be an integer, not True"):
        cfg.replace(capacity=True)
    assert type(cfg.replace(capacity=np.int64(32)).capacity) is int
    with raises(TypeError, "Seed must be an integer, not 1.0"):
        cfg.replace(seed=1.0)
    assert Lfsr(np.uint32(7)).__class__ is Lfsr
    with raises(TypeError, "Iterations must be an integer, not 16.0"):
        Cordic(16.0)
    with raises(ValueError, "Input bits must be an integer from 14 to 24, not 25"):
        Cordic(input_bits=25)
    with raises(TypeError, "Guard bits must be an integer, not False"):
        Cordic(16, False)
    region = Region.cells((0, 0), (8, 8))
    with raises(TypeError, "Goal bias must be an integer, not 0.5"):
        Sampler(1, region, goal_bias=0.5)
    with raises(ValueError, "Goal bias must be an integer from 0 to 65535, not 65536"):
        Sampler(1, region, goal=(0, 0), goal_bias=65536)
    with raises(TypeError, "Box shift must be an integer, not 8.0"):
        BoxGrid((0, 0), 8.0, (4, 4))
    with raises(ValueError, "Box shift must be an integer from 0 to 24, not 25"):
        BoxGrid((0, 0), 25, (4, 4))
    with raises(TypeError, "Boxes per axis must be an integer, not 4.0"):
        BoxGrid((0, 0), 8, (4.0, 4))
    assert BoxGrid((0, 0), 8, (np.int64(4), 4)).dims == (4, 4)
    with raises(TypeError, "Capacity must be an integer, not '1'"):
        BoxTree(BoxGrid((0, 0), 8, (4, 4)), "1")
    with raises(ValueError, "Nodes must be a positive integer, not 0"):
        explore(plan, 0)
    with raises(TypeError, "Nodes must be an integer, not 10.0"):
        explore(plan, 10.0)
    grid = builtin_map("map1", dims=2).resample(64)
    with raises(ValueError, "Seed must be a non-negative integer, not -1"):
        plan_exploration(grid, make_kinematics("differential"), 2, seed=-1)


def test_fixed_and_power():
    with raises(TypeError, "Integer bits must be an integer, not 8.0"):
        QFormat(8.0, 8)
    with raises(ValueError, "Fraction bits must be a non-negative integer, not -2"):
        QFormat(8, -2)
    assert QFormat(np.int8(8), 8).int_bits == 8
    with raises(TypeError, "Resource count 'dsp' must be an integer, not True"):
        estimate_power({"dsp": True})
    with raises(ValueError, "Resource count 'lut' must be a non-negative integer, not -1"):
        estimate_power({"lut": -1})


def test_maps():
    grid = builtin_map("map1", dims=2)
    with raises(MapError, "Grid size must be a positive integer, not 0"):
        grid.resample(0)
    with raises(TypeError, "Grid size must be an integer, not 2.5"):
        grid.resample((2.5, 64))
    assert grid.resample(np.int64(64)).shape == grid.resample(64).shape
    with raises(MapError, "Levels must be an integer from 1 to 512, not 0"):
        grid.resample(64).extrude(0)
    with raises(TypeError, "Levels must be an integer, not 8.0"):
        grid.resample(64).extrude(8.0)
    small = grid.resample(64)
    with raises(MapError, "Number of cores must be a positive integer, not 0"):
        kmeans_starts(small, 0, 1)
    with raises(TypeError, "Number of cores must be an integer, not 1.5"):
        kmeans_starts(small, 1.5, 1)


def test_planning(plan):
    with raises(TypeError, "Number of modules must be an integer, not 6.0"):
        solve_m(6.0, 25)
    with raises(TypeError, "Number of modules must be an integer, not True"):
        solve_m(True, 25)
    with raises(TypeError, "Number of modules must be an integer, not 8.0"):
        objective(8.0, 3)
    assert solve_m(np.int64(8), 25).n == 8
    cells = [tuple(v >> 8 for v in plan.kinematics.position(c.start)) for c in plan.configs]
    with raises(TypeError, "Number of combinatorial cores must be an integer, not 1.0"):
        tag_cores(plan.grid, cells, 1.0)
    with raises(ValueError, "Number of combinatorial cores must be an integer from 1 to 4, not 0"):
        tag_cores(plan.grid, cells, 0)
    with raises(TypeError, "Number of combinatorial cores must be an integer, not 2.0"):
        combinatorial_cores(plan, 2.0)
    with raises(ValueError, "Number of combinatorial cores must be an integer from 0 to 4, not 5"):
        combinatorial_cores(plan, 5)


def test_ompl_baseline_arguments():
    """Checked before OMPL is imported, so this runs without it."""
    from hybrid_rrt.bench.ompl_baseline import ompl_time_to_nodes

    grid = builtin_map("map1", dims=2)
    with raises(TypeError, "nodes must be an integer, not 10.0"):
        ompl_time_to_nodes(grid, "differential", nodes=10.0)
    with raises(ValueError, "nodes must be an integer of at least 2, not 1"):
        ompl_time_to_nodes(grid, "differential", nodes=1)
    with raises(ValueError, "reps must be a positive integer, not 0"):
        ompl_time_to_nodes(grid, "differential", nodes=10, reps=0)
    with raises(TypeError, "seed must be an integer, not True"):
        ompl_time_to_nodes(grid, "differential", nodes=10, seed=True)

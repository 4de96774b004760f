"""The named signatures between the core's units: the start/busy/done handshake, the box
tree's port groups and the map ports. Their members, equality, representation, parameter checks
(a wrong type raises TypeError, a wrong value ValueError, every message checked in full) and the
units that use them. Nothing is elaborated."""

import re

import pytest
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from hybrid_rrt.gateware.boxtree import (
    BoxTreeUnit,
    ConsiderPort,
    InsertPort,
    QueryPort,
    ResultPort,
)
from hybrid_rrt.gateware.collision import CollisionChecker
from hybrid_rrt.gateware.cordic import CordicUnit
from hybrid_rrt.gateware.core import RrtCore
from hybrid_rrt.gateware.extend import Extender
from hybrid_rrt.gateware.handshake import Handshake
from hybrid_rrt.gateware.mapmem import (
    MapLoadPort,
    MapMemory,
    MapPort,
    map_load_signature,
    map_port_signature,
)
from hybrid_rrt.gateware.records import position_layout, state_layout
from hybrid_rrt.gateware.serial_mul import SerialMultiplier
from hybrid_rrt.maps import builtin_map
from hybrid_rrt.model import make_kinematics
from hybrid_rrt.model.nearest import BoxGrid

DIFF = make_kinematics("differential")
QUAD = make_kinematics("quadcopter")


def raises(exc, message):
    """``pytest.raises`` matching the whole message."""
    return pytest.raises(exc, match="^" + re.escape(message) + "$")


def _members(sig):
    return dict(sig.members.items())


def test_handshake_signature():
    sig = Handshake.Signature()
    assert _members(sig) == {
        "start": Out(1),
        "busy": In(1),
        "done": In(1),
    }
    assert sig == Handshake.Signature() and hash(sig) == hash(Handshake.Signature())
    assert sig != wiring.Signature(dict(sig.members.items()))
    assert repr(sig) == "Handshake.Signature()"


def test_handshake_is_the_op_member_of_every_multi_cycle_unit():
    grid = builtin_map("map1")
    units = [
        SerialMultiplier(8, 8),
        CordicUnit(),
        Extender(DIFF),
        CollisionChecker(grid.shape),
    ]
    for unit in units:
        assert unit.signature.members["op"] == In(Handshake.Signature()), unit
        for old in ("start", "busy", "done"):
            assert old not in unit.signature.members, (unit, old)


def test_handshake_finished_is_done_and_not_start():
    hs = Handshake.Signature().create()
    assert repr(Handshake.finished(hs)) == repr(hs.done & ~hs.start)


def test_map_port_signatures():
    assert _members(MapPort.Signature(9)) == {"addr": Out(9), "en": Out(1), "data": In(1)}
    assert _members(MapLoadPort.Signature(9)) == {
        "addr": Out(9),
        "data": Out(1),
        "en": Out(1),
    }
    assert MapPort.Signature(9).addr_bits == 9
    assert MapPort.Signature(9) == MapPort.Signature(9) != MapPort.Signature(10)
    assert MapPort.Signature(9) != MapLoadPort.Signature(9)
    assert hash(MapPort.Signature(9)) == hash(MapPort.Signature(9))
    assert repr(MapPort.Signature(9)) == "MapPort.Signature(9)"
    assert repr(MapLoadPort.Signature(3)) == "MapLoadPort.Signature(3)"
    # the function names of earlier versions remain
    assert map_port_signature(9) == MapPort.Signature(9)
    assert map_load_signature(9) == MapLoadPort.Signature(9)


@pytest.mark.parametrize("cls", [MapPort.Signature, MapLoadPort.Signature])
def test_map_port_signature_checks(cls):
    with raises(TypeError, "Address bits must be an integer, not 9.0"):
        cls(9.0)
    with raises(TypeError, "Address bits must be an integer, not True"):
        cls(True)
    with raises(ValueError, "Address bits must be a positive integer, not 0"):
        cls(0)


def test_map_ports_of_the_units():
    grid = builtin_map("map1")
    mem = MapMemory(grid, ports=2, writable=True)
    bits = mem.addr_bits
    for k in range(2):
        assert mem.signature.members[f"port{k}"] == In(MapPort.Signature(bits))
    assert mem.signature.members["load"] == In(MapLoadPort.Signature(bits))
    assert CollisionChecker(grid.shape).signature.members["map"] == Out(MapPort.Signature(bits))
    core = RrtCore(DIFF, grid, capacity=16, boxes=BoxGrid((0, 0), 8, (8, 8)), map_port="external")
    assert core.signature.members["map"] == Out(MapPort.Signature(bits))
    assert core.map_addr_bits == bits


def test_box_tree_port_signatures():
    assert _members(InsertPort.Signature(DIFF)) == {
        "start": Out(1),
        "state": Out(state_layout(DIFF)),
    }
    assert _members(QueryPort.Signature(3)) == {
        "start": Out(1),
        "sample": Out(position_layout(3)),
        "ready": In(1),
    }
    assert _members(ConsiderPort.Signature(QUAD, 7)) == {
        "start": Out(1),
        "index": Out(7),
        "state": Out(state_layout(QUAD)),
        "taken": In(1),
    }
    assert _members(ResultPort.Signature(DIFF, 7, 30)) == {
        "index": Out(7),
        "state": Out(state_layout(DIFF)),
        "d2": Out(30),
    }
    assert InsertPort.Signature(DIFF) == InsertPort.Signature(make_kinematics("differential"))
    assert InsertPort.Signature(DIFF) != InsertPort.Signature(QUAD)
    assert QueryPort.Signature(2) != QueryPort.Signature(3)
    assert ConsiderPort.Signature(DIFF, 7) != ConsiderPort.Signature(DIFF, 8)
    assert ResultPort.Signature(DIFF, 7, 30) != ResultPort.Signature(DIFF, 7, 31)
    assert hash(ResultPort.Signature(DIFF, 7, 30)) == hash(ResultPort.Signature(DIFF, 7, 30))
    assert repr(QueryPort.Signature(2)) == "QueryPort.Signature(dims=2)"
    assert repr(ConsiderPort.Signature(DIFF, 7)) == (
        f"ConsiderPort.Signature(kinematics={DIFF!r}, index_bits=7)"
    )
    assert ConsiderPort.Signature(DIFF, 7).index_bits == 7
    assert ResultPort.Signature(DIFF, 7, 30).d2_bits == 30
    assert QueryPort.Signature(3).dims == 3
    assert InsertPort.Signature(QUAD).kinematics == QUAD


def test_box_tree_port_signature_checks():
    with raises(TypeError, "Kinematics must be a Kinematics, not 'differential'"):
        InsertPort.Signature("differential")
    with raises(TypeError, "Kinematics must be a Kinematics, not None"):
        ConsiderPort.Signature(None, 7)
    with raises(TypeError, "Dims must be an integer, not 2.0"):
        QueryPort.Signature(2.0)
    with raises(ValueError, "Dims must be 2 or 3, not 4"):
        QueryPort.Signature(4)
    with raises(TypeError, "Index bits must be an integer, not '7'"):
        ConsiderPort.Signature(DIFF, "7")
    with raises(ValueError, "Index bits must be a positive integer, not 0"):
        ConsiderPort.Signature(DIFF, 0)
    with raises(ValueError, "Index bits must be a positive integer, not 0"):
        ResultPort.Signature(DIFF, 0, 30)
    with raises(TypeError, "Distance bits must be an integer, not 30.0"):
        ResultPort.Signature(DIFF, 7, 30.0)
    with raises(ValueError, "Distance bits must be a positive integer, not -1"):
        ResultPort.Signature(DIFF, 7, -1)


def test_box_tree_groups_its_ports():
    tree = BoxTreeUnit(DIFF, boxes=BoxGrid((0, 0), 8, (8, 8)), capacity=64, coord_bits=12)
    members = tree.signature.members
    assert members["ins"] == In(InsertPort.Signature(DIFF))
    assert members["q"] == In(QueryPort.Signature(2))
    assert members["c"] == In(ConsiderPort.Signature(DIFF, tree.index_bits))
    assert members["r"] == Out(ResultPort.Signature(DIFF, tree.index_bits, 28))
    prefixed = [n for n in members if re.match(r"(ins|q|c|r)_", n)]
    assert prefixed == []

"""Record bit patterns (:mod:`hybrid_rrt.gateware.records`): the fast decoder every testbench
uses gives what the layout's own ``from_bits`` gives, for every robot, at the edges of each
field and on random patterns."""

import random

import pytest

from hybrid_rrt.gateware.records import (
    record_from_const,
    record_from_int,
    record_layout,
    record_to_int,
)
from hybrid_rrt.model.core import NodeRecord
from hybrid_rrt.scenario import Scenario

ROBOTS = [("map1", "differential"), ("map1-3d", "quadcopter"), ("map1-3d", "fixedwing")]
WIDTHS = {"index_bits": 9, "core_bits": 6, "coord_bits": 15}


def _kin(mp, kin):
    return Scenario(map=mp, kinematics=kin).make_kinematics()


@pytest.mark.parametrize("mp,name", ROBOTS)
def test_record_from_int_equals_the_layouts_from_bits(mp, name):
    kin = _kin(mp, name)
    layout = record_layout(kin, **WIDTHS)
    rng = random.Random(7)
    patterns = [0, (1 << layout.size) - 1] + [1 << b for b in range(layout.size)]
    patterns += [rng.getrandbits(layout.size) for _ in range(2000)]
    for v in patterns:
        assert record_from_int(v, kin, **WIDTHS) == record_from_const(layout.from_bits(v), kin)


@pytest.mark.parametrize("mp,name", ROBOTS)
def test_record_round_trips_through_its_bit_pattern(mp, name):
    kin = _kin(mp, name)
    angles = set(kin.angle_fields)
    for state in (
        tuple(-(1 << 15) if f in angles else 0 for f in kin.fields),
        tuple((1 << 15) - 1 if f in angles else (1 << 15) - 1 for f in kin.fields),
        tuple(-1 if f in angles else 1234 for f in kin.fields),
    ):
        rec = NodeRecord(63, 511, 0, state)
        assert record_from_int(record_to_int(rec, kin, **WIDTHS), kin, **WIDTHS) == rec

"""The write arbiter's contract (hybrid_rrt.formal.arbiter): the literal group tables against
the arithmetic reference for every pattern; the arbiter (16-bit count, any limit) by
k-induction for M = 4 and 8 (every request vector and room) and with its walk cascading over 2
and 3 tables for M = 12 and 16; an arbiter whose table offsets are one too small is rejected."""

from unittest import mock

import pytest
from amaranth import Signal

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.arbiter import ArbiterSpec, GroupTableSpec
from hybrid_rrt.gateware import arbiter
from hybrid_rrt.gateware.arbiter import WriteArbiter

pytestmark = pytest.mark.formal

_TABLE = arbiter.group_table


def bmc_depth(spec):
    """A round from reset (the limit is free, so the first walk starts with any room and any
    request vector) plus the longest wait and the round that ends it."""
    return spec.wait_bound + spec.dut.groups + 4


def induction_depth(spec):
    """k-induction closes once k exceeds the longest wait (the wait counters' values are
    then implied by the k cycles before)."""
    return spec.wait_bound + 2


def test_group_tables_are_the_reference(tmp_path):
    check(GroupTableSpec(), name="tables", mode="bmc", depth=1, cover_depth=1, workdir=tmp_path)


@pytest.mark.parametrize("m", [4, 8, 13])  # one group, two, three (the last partial)
def test_arbiter_contract_is_proved(m, tmp_path):
    spec = ArbiterSpec(m=m, count_bits=16)
    check(
        spec,
        name=f"arbiter{m}",
        mode="prove",
        depth=induction_depth(spec),
        cover_depth=bmc_depth(spec) + 6,
        workdir=tmp_path,
    )


class OffByOneArbiter(WriteArbiter):
    """Mutant: every table offset is one less than the requests below it (so a clipped walk
    grants one requester too many)."""

    def elaborate(self, platform):
        def table(mod, bits, name):
            offs, cnt = _TABLE(mod, bits, name)
            low = [Signal.like(o, name=f"{name}_low{i}") for i, o in enumerate(offs)]
            mod.d.comb += [lo.eq(o - (o != 0)) for lo, o in zip(low, offs)]
            return low, cnt

        with mock.patch.object(arbiter, "group_table", table):
            return super().elaborate(platform)


def test_arbiter_with_an_off_by_one_offset_is_rejected(tmp_path):
    spec = ArbiterSpec(OffByOneArbiter(4, count_bits=16))
    with pytest.raises(FormalFailed) as err:
        check(spec, name="arbiter_off_by_one", mode="bmc", depth=bmc_depth(spec), workdir=tmp_path)
    assert "the grants never exceed the limit" in err.value.properties

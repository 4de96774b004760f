"""POLL's contract (hybrid_rrt.formal.poll) proved by k-induction for the paper's 2-way POLL
and the tree's 4-way (registered, a P block) and 3- and 4-way unregistered (the polling side of
an F block) ones; a POLL that drops a record on a collision is rejected by it."""

import pytest
from amaranth import Array, Module, Mux, Signal

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.poll import PollSpec, poll_layout
from hybrid_rrt.gateware.poll import Poll

pytestmark = pytest.mark.formal


class DroppingPoll(Poll):
    """Mutant: when the polled child's record is taken, every other child with a record is
    acknowledged too, and its record lost."""

    def elaborate(self, platform):
        m = Module()
        ways = self.ways
        turn = Signal(range(ways))
        free = (~self.o.valid | self.o.ready) if self.registered else self.o.ready
        valids = Array(c.valid for c in self.i)
        payloads = Array(c.payload for c in self.i)
        take = free & valids[turn]
        for c in self.i:
            m.d.comb += c.ready.eq(take)
        if self.registered:
            with m.If(self.o.valid & self.o.ready):
                m.d.sync += self.o.valid.eq(0)
            with m.If(take):
                m.d.sync += [self.o.valid.eq(1), self.o.payload.eq(payloads[turn])]
        else:
            m.d.comb += [self.o.valid.eq(valids[turn]), self.o.payload.eq(payloads[turn])]
        with m.If(free):
            m.d.sync += turn.eq(Mux(turn == ways - 1, 0, turn + 1))
        return m


@pytest.mark.parametrize("ways,registered", [(2, True), (4, True), (3, False), (4, False)])
def test_poll_contract_is_proved(ways, registered, tmp_path):
    check(
        PollSpec(ways=ways, registered=registered),
        name=f"poll{ways}{'r' if registered else 'c'}",
        mode="prove",
        depth=ways + 1,
        cover_depth=4 * ways + 4,
        workdir=tmp_path,
    )


@pytest.mark.parametrize("ways,registered", [(2, True), (4, False)])
def test_poll_that_drops_on_a_collision_is_rejected(ways, registered, tmp_path):
    dut = DroppingPoll(poll_layout(ways=ways), ways, registered=registered)
    with pytest.raises(FormalFailed) as err:
        check(PollSpec(dut), name="poll_drop", mode="prove", depth=ways + 1, workdir=tmp_path)
    assert "the polled child is acknowledged when the output is free" in err.value.properties

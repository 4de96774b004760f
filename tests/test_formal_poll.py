"""POLL's contract (hybrid_rrt.formal.poll) proved by k-induction, and a POLL that drops a
record on a collision rejected by it."""

import pytest
from amaranth import Module, Mux, Signal

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.poll import PollSpec, poll_layout
from hybrid_rrt.gateware.poll import Poll

pytestmark = pytest.mark.formal


class DroppingPoll(Poll):
    """Mutant: when both children offer a record, both are acknowledged, the other one's lost."""

    def elaborate(self, platform):
        m = Module()
        turn = Signal()
        free = ~self.o.valid | self.o.ready
        take = free & Mux(turn, self.b.valid, self.a.valid)
        both = self.a.valid & self.b.valid
        m.d.comb += [self.a.ready.eq(take & (~turn | both)), self.b.ready.eq(take & (turn | both))]
        with m.If(self.o.valid & self.o.ready):
            m.d.sync += self.o.valid.eq(0)
        with m.If(take):
            m.d.sync += [
                self.o.valid.eq(1),
                self.o.payload.eq(Mux(turn, self.b.payload, self.a.payload)),
            ]
        with m.If(free):
            m.d.sync += turn.eq(~turn)
        return m


def test_poll_contract_is_proved(tmp_path):
    check(PollSpec(), name="poll", mode="prove", depth=3, cover_depth=12, workdir=tmp_path)


def test_poll_that_drops_on_a_collision_is_rejected(tmp_path):
    with pytest.raises(FormalFailed) as err:
        check(
            PollSpec(DroppingPoll(poll_layout())),
            name="poll_drop",
            mode="prove",
            depth=3,
            workdir=tmp_path,
        )
    assert "the polled child is acknowledged when the output is free" in err.value.properties

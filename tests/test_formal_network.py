"""The stream-network contract (hybrid_rrt.formal.network) by BMC: the FWFT FIFO wrapper and the
hierarchical tree with small records (the paper's binary tree at N = 4; the default 4-way tree
at N = 8, two P blocks under an F root, and at N = 5, where one input passes straight to the F
root); a FIFO that takes a record while full (and so loses one) and trees whose POLLs drop a
record on a collision are rejected."""

from unittest import mock

import pytest
from test_formal_poll import DroppingPoll

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.network import NetworkSpec
from hybrid_rrt.formal.streams import tagged_layout
from hybrid_rrt.gateware import hierarchy
from hybrid_rrt.gateware.hierarchy import HierarchicalNetwork
from hybrid_rrt.gateware.stream_fifo import StreamFifo

pytestmark = pytest.mark.formal

FIFO_DEPTH = 4
FIFO_LAYOUT = tagged_layout(1, 5, 2)


def fifo_spec(dut):
    # a record waits for the records ahead of it (depth - 1) in ready cycles; a full FIFO
    # takes a record by the first ready cycle; both bounds are covered exactly
    return NetworkSpec(
        dut,
        layout=FIFO_LAYOUT,
        inputs=lambda d: [d.i],
        capacity=FIFO_DEPTH,
        latency=FIFO_DEPTH - 1,
        wait=1,
        level=lambda d: d.level,
    )


#: a fill of the FIFO (depth + 1 cycles), its drain, and the bounds after it
FIFO_BMC = 2 * FIFO_DEPTH + 6

#: name -> (N, radix, FIFO depth, BMC depth, cover depth, latency and wait bounds). The BMC
#: depth covers a pipeline fill plus a FIFO fill: the whole tree is full (the storage cover:
#: every P register and FIFO slot holds a record) at step 3 or 4 and the latency bound is
#: reached at step 6 or 7, so the 11 cycles check the contract for 6 cycles after the tree
#: fills up. Each further BMC step costs about three times the last from step 9 on (8-quad,
#: yices with --syn: depth 11 about 8 s, 12 about 30 s; the earlier depth 14 took 6 minutes), so
#: only the covers go further: in a 4-way tree input 0 is polled every fourth cycle, and its
#: capacity (a P register and a FIFO, 3 records) is reached at step 13, the wait bound at step
#: 11 (5-quad) or 12 (8-quad); in the binary tree every cover is reached by step 8. The
#: capacity is the tree's (a P register and a FIFO per F level). The bounds were found as the
#: largest latency and wait the covers reach at depths 14 and 18 (the same).
TREES = {
    "4-binary": (4, 2, 2, 11, 11, 3, 4),
    "8-quad": (8, 4, 2, 11, 14, 3, 8),
    "5-quad": (5, 4, 2, 11, 14, 3, 8),
}


def tree_spec(name, dut=None):
    n, radix, fifo_depth, _, _, latency, wait = TREES[name]
    layout = tagged_layout((n - 1).bit_length(), 4, 1)
    if dut is None:
        dut = HierarchicalNetwork(layout, n, fifo_depth=fifo_depth, radix=radix)
    return NetworkSpec(
        dut,
        layout=layout,
        inputs=lambda d: list(d.i),
        capacity=dut.capacity,
        # every P block's register and every F block's FIFO slots
        storage=len(dut.levels[0]) + dut.fifos * fifo_depth,
        latency=latency,
        wait=wait,
    )


def test_fifo_contract(tmp_path):
    check(
        fifo_spec(StreamFifo(FIFO_LAYOUT, FIFO_DEPTH)),
        name="fifo",
        mode="bmc",
        depth=FIFO_BMC,
        cover_depth=FIFO_BMC,
        workdir=tmp_path,
    )


class OverfullFifo(StreamFifo):
    """Mutant: always ready, so a record written while the FIFO is full is lost."""

    def elaborate(self, platform):
        m = super().elaborate(platform)
        m.d.comb += self.i.ready.eq(1)
        return m


def test_fifo_that_takes_a_record_while_full_is_rejected(tmp_path):
    with pytest.raises(FormalFailed) as err:
        check(
            fifo_spec(OverfullFifo(FIFO_LAYOUT, FIFO_DEPTH)),
            name="fifo_overfull",
            mode="bmc",
            depth=FIFO_BMC,
            workdir=tmp_path,
        )
    assert "records in flight: the level" in err.value.properties


@pytest.mark.parametrize("name", sorted(TREES))
def test_tree_contract(name, tmp_path):
    depth, cover_depth = TREES[name][3:5]
    check(
        tree_spec(name),
        name=f"tree{name}",
        mode="bmc",
        depth=depth,
        cover_depth=cover_depth,
        syn=True,
        workdir=tmp_path,
    )


class DroppingTree(HierarchicalNetwork):
    """Mutant: every POLL of the tree acknowledges both children on a collision."""

    def elaborate(self, platform):
        with mock.patch.object(hierarchy, "Poll", DroppingPoll):
            return super().elaborate(platform)


@pytest.mark.parametrize("name", ["4-binary", "8-quad"])
def test_tree_whose_poll_drops_on_a_collision_is_rejected(name, tmp_path):
    n, radix, fifo_depth, depth, _, _, _ = TREES[name]
    layout = tagged_layout((n - 1).bit_length(), 4, 1)
    spec = tree_spec(name, DroppingTree(layout, n, fifo_depth=fifo_depth, radix=radix))
    with pytest.raises(FormalFailed) as err:
        check(spec, name="tree_drop", mode="bmc", depth=depth, syn=True, workdir=tmp_path)
    assert "each tag's records come out once each, in order" in err.value.properties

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

#: name -> (N, radix, FIFO depth, BMC depth, latency and wait bounds reached within that
#: depth); the depth covers the pipeline (a P register, an F FIFO) plus a FIFO fill. The
#: capacity is the tree's (a P register and a FIFO per F level), reached too. The bounds were
#: found as the largest latency and wait the covers reach at depths 14 and 18 (the same).
TREES = {
    "4-binary": (4, 2, 2, 14, 3, 4),
    "8-quad": (8, 4, 2, 14, 3, 8),
    "5-quad": (5, 4, 2, 14, 3, 8),
}


def tree_spec(name, dut=None):
    n, radix, fifo_depth, _, latency, wait = TREES[name]
    layout = tagged_layout((n - 1).bit_length(), 4, 1)
    if dut is None:
        dut = HierarchicalNetwork(layout, n, fifo_depth=fifo_depth, radix=radix)
    return NetworkSpec(
        dut,
        layout=layout,
        inputs=lambda d: list(d.i),
        capacity=dut.capacity,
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
    depth = TREES[name][3]
    check(
        tree_spec(name),
        name=f"tree{name}",
        mode="bmc",
        depth=depth,
        cover_depth=depth,
        workdir=tmp_path,
    )


class DroppingTree(HierarchicalNetwork):
    """Mutant: every POLL of the tree acknowledges both children on a collision."""

    def elaborate(self, platform):
        with mock.patch.object(hierarchy, "Poll", DroppingPoll):
            return super().elaborate(platform)


@pytest.mark.parametrize("name", ["4-binary", "8-quad"])
def test_tree_whose_poll_drops_on_a_collision_is_rejected(name, tmp_path):
    n, radix, fifo_depth, depth, _, _ = TREES[name]
    layout = tagged_layout((n - 1).bit_length(), 4, 1)
    spec = tree_spec(name, DroppingTree(layout, n, fifo_depth=fifo_depth, radix=radix))
    with pytest.raises(FormalFailed) as err:
        check(spec, name="tree_drop", mode="bmc", depth=depth, workdir=tmp_path)
    assert "each tag's records come out once each, in order" in err.value.properties

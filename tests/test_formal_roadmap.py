"""The roadmap's contract (hybrid_rrt.formal.roadmap) by BMC: 2 ports, 6 records; a roadmap
that acknowledges a port the arbiter refused (so the record is lost) is rejected."""

import pytest

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.roadmap import RoadmapSpec, roadmap_layout
from hybrid_rrt.gateware.roadmap import Roadmap

pytestmark = pytest.mark.formal

PORTS, DEPTH = 2, 6
#: filling the 6 records (2 every two cycles in the arbiter's tight rounds), the walker's sweep
#: (one bank a cycle) and a read, with margin
BMC = 16


def test_roadmap_contract(tmp_path):
    check(
        RoadmapSpec(ports=PORTS, depth=DEPTH),
        name="roadmap",
        mode="bmc",
        depth=BMC,
        cover_depth=BMC,
        workdir=tmp_path,
    )


class LeakyRoadmap(Roadmap):
    """Mutant: port 0 is acknowledged whenever it offers a record, granted or not."""

    def elaborate(self, platform):
        m = super().elaborate(platform)
        m.d.comb += self.i[0].ready.eq(self.i[0].valid)
        return m


def test_roadmap_that_acknowledges_a_refused_record_is_rejected(tmp_path):
    dut = LeakyRoadmap(roadmap_layout(PORTS), ports=PORTS, depth=DEPTH, count_bits=4)
    with pytest.raises(FormalFailed) as err:
        check(RoadmapSpec(dut), name="roadmap_leak", mode="bmc", depth=BMC, workdir=tmp_path)
    assert "a bank holds its port's transfers" in err.value.properties

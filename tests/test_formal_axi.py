"""The AXI4-Lite slave's contract (hybrid_rrt.formal.axi) by k-induction, with the accelerator
behind it free; a slave that lowers BVALID without BREADY and one that answers an unmapped read
OKAY are rejected."""

import pytest

from hybrid_rrt.formal import FormalFailed, check
from hybrid_rrt.formal.axi import AxiSpec, FreeSystemAxi
from hybrid_rrt.gateware.axi import OKAY
from hybrid_rrt.scenario import Scenario

pytestmark = pytest.mark.formal

PLAN = Scenario(map="map1", kinematics="differential", n=1, seed=3, nodes=8, capacity=8).plan()


def slave(cls=FreeSystemAxi):
    return cls(PLAN, arch="hierarchical", depth=8)


def test_axi_contract_is_proved(tmp_path):
    check(AxiSpec(slave()), name="axi", mode="prove", depth=4, cover_depth=10, workdir=tmp_path)


class ImpatientAxi(FreeSystemAxi):
    """Mutant: BVALID is up for one cycle only, taken or not (the response is lost)."""

    def elaborate(self, platform):
        m = super().elaborate(platform)
        with m.If(self.s_axi_bvalid):
            m.d.sync += self.s_axi_bvalid.eq(0)
        return m


class OkayAxi(FreeSystemAxi):
    """Mutant: every read answers OKAY, unmapped ones too."""

    def elaborate(self, platform):
        m = super().elaborate(platform)
        m.d.sync += self.s_axi_rresp.eq(OKAY)
        return m


@pytest.mark.parametrize(
    "mutant,broken",
    [
        (ImpatientAxi, "VALID held until READY"),
        (OkayAxi, "a read answers SLVERR exactly if unmapped"),
    ],
    ids=["impatient", "okay"],
)
def test_broken_axi_slave_is_rejected(mutant, broken, tmp_path):
    with pytest.raises(FormalFailed) as err:
        # BMC deep enough for a write and a read to be answered (the induction's base case
        # of 4 cycles is not)
        check(AxiSpec(slave(mutant)), name=mutant.__name__, mode="bmc", depth=8, workdir=tmp_path)
    assert broken in err.value.properties

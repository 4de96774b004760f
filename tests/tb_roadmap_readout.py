"""cocotb test of the free-running wrapper's read-out of memory rows on a BankedMemory
(tests/test_roadmap_readout.py): the rows give what the read port gives."""

from pathlib import Path

import cocotb
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

from hybrid_rrt.sim import tb_args, tb_output
from hybrid_rrt.sim.verilog import READOUT_FILE


def word(bank, index):
    return (bank << 13) | index


@cocotb.test()
async def rows_against_port(dut):
    """Append ``fills[p]`` records to bank ``p`` (all banks in the same cycles), then read the
    compact space through ``r_addr`` / ``r_data`` and through the rows for each count of
    ``reads``. Output: ``port`` (the words by address), ``rows`` (one list per read-out)."""
    args = tb_args(required=("fills", "width", "reads"))
    fills, width, ports = args["fills"], args["width"], len(args["fills"])
    dut.rst.value = 1
    dut.clear.value = 0
    dut.w_en.value = 0
    dut.w_data.value = 0
    dut.r_addr.value = 0
    dut.tb_read_go.value = 0
    dut.tb_read_n.value = 0
    for _ in range(3):
        await FallingEdge(dut.clk)
    dut.rst.value = 0
    for i in range(max(fills)):
        en, data = 0, 0
        for p in range(ports):
            if i < fills[p]:
                en |= 1 << p
                data |= word(p, i) << (p * width)
        dut.w_en.value = en
        dut.w_data.value = data
        await FallingEdge(dut.clk)
    dut.w_en.value = 0
    for _ in range(2 * ports + 2):  # the walker's sweep without a write
        await FallingEdge(dut.clk)
    assert int(dut.settled.value), "the read view did not settle"
    port = []
    for a in range(sum(fills)):
        dut.r_addr.value = a
        await RisingEdge(dut.clk)
        await ReadOnly()
        port.append(int(dut.r_data.value))
        await FallingEdge(dut.clk)
    rows = []
    for n in args["reads"]:
        dut.tb_read_n.value = n
        dut.tb_read_go.value = 1
        await RisingEdge(dut.tb_read_done)
        dut.tb_read_go.value = 0
        rows.append([int(w, 16) for w in Path(READOUT_FILE).read_text().split()])
        await FallingEdge(dut.clk)
        await FallingEdge(dut.clk)
        assert not int(dut.tb_read_done.value), "tb_read_done stayed high without tb_read_go"
    tb_output(port=port, rows=rows)

"""The fast path's read-out of a roadmap from its memory rows (``free_running``'s
``readout_rows``, :meth:`BankedMemory.rows`) gives the words the read port gives, in
Verilator: a bank of two rows read across the row boundary, an empty bank, partial counts; and
the rows in the wrong order give other words (the comparison can fail)."""

import pytest
from amaranth import unsigned

from hybrid_rrt import sim
from hybrid_rrt.gateware.roadmap import BankedMemory, MemoryRow
from hybrid_rrt.sim.verilog import free_running

WIDTH = 16
DEPTHS = (4100, 40, 300)  # bank 0 is two rows: 4,096 and 4 records
FILLS = [4098, 0, 123]


def _words():
    return [(p << 13) | i for p, f in enumerate(FILLS) for i in range(f)]


def _run(rows):
    mem = BankedMemory(unsigned(WIDTH), depths=DEPTHS)
    text = free_running(
        sim.emit_verilog(mem, "banked"), "banked", name="banked_free", readout_rows=rows(mem)
    )
    b = sim.build(text, "banked_free", sim="verilator", timing=True)
    total = sum(FILLS)
    reads = [total, total - 7, 4097, 1, 0, total + 5]
    out = sim.run(
        b, "tb_roadmap_readout", args={"fills": FILLS, "width": WIDTH, "reads": reads}
    ).output
    return out, reads


def test_rows_of_a_banked_memory():
    mem = BankedMemory(unsigned(WIDTH), depths=DEPTHS)
    assert mem.rows() == (
        MemoryRow("bank0_row0", "fill0", 0, 4096),
        MemoryRow("bank0_row1", "fill0", 4096, 4),
        MemoryRow("bank1", "fill1", 0, 40),
        MemoryRow("bank2", "fill2", 0, 300),
    )
    assert mem.rows()[2].below("x") == MemoryRow("x.bank1", "x.fill1", 0, 40)


@pytest.mark.sim
def test_the_rows_read_out_what_the_read_port_reads():
    sim.require("verilator")
    out, reads = _run(lambda mem: mem.rows())
    assert out["port"] == _words()
    for n, got in zip(reads, out["rows"]):
        assert got == _words()[:n], n


@pytest.mark.sim
def test_rows_in_the_wrong_order_read_other_words():
    sim.require("verilator")
    out, reads = _run(lambda mem: tuple(reversed(mem.rows())))
    assert out["port"] == _words()
    assert out["rows"][0] != out["port"] and sorted(out["rows"][0]) == sorted(out["port"])

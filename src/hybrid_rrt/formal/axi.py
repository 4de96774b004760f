"""The contract of the AXI4-Lite slave :class:`~hybrid_rrt.gateware.axi.RrtAxiLite`, under a
compliant master, for k-induction.

The accelerator behind the slave is replaced by :class:`FreeSystem`: the real system's ports,
its outputs (``busy``, ``done``, ``count``, ``r_data``, ...) free in every cycle, so the bus
properties hold whatever the accelerator does (a run, a soft reset, a hang). The master obeys
AXI (each of AW, W and AR holds ``VALID`` and its payload until ``READY``; ``BREADY``,
``RREADY`` and ``ext_start`` are free). Asserted in every cycle:

1. *one response per request*: B handshakes never outrun AW or W handshakes, nor R
   handshakes AR ones; at most one write and one read are outstanding; ``BVALID`` (``RVALID``)
   only while a write (read) is outstanding, so each request gets exactly one response;
2. *bounded response*: ``BVALID`` rises by the 2nd cycle after a write's address and data are
   both in, ``RVALID`` by the 2nd cycle after a read's address;
3. *VALID held until READY*: ``BVALID`` with ``BRESP``, ``RVALID`` with ``RDATA``/``RRESP``;
4. *responses*: a write answers SLVERR exactly when its word is not CONTROL, STATUS, TARGET or
   a configuration word, or is TARGET/configuration while the accelerator was busy or starting
   (refused); a read answers SLVERR exactly when its word is not a register, a configuration
   word or a record word of a slot below DEPTH; a read of ID returns ``ID_VALUE``.

Soft reset resets only the accelerator, so 1 and 2 hold across it; covers show a response
given while a soft reset is in progress. Covers also show a refused write, an unmapped read and
write, an OKAY read of the roadmap window and back-to-back responses.
"""

from amaranth import Cat, Elaboratable, Module, Mux, Signal
from amaranth.asserts import AnySeq
from amaranth.hdl import Assert, Cover
from amaranth.lib import wiring

from ..gateware.axi import ID_VALUE, OKAY, REGISTERS, SLVERR, RrtAxiLite
from .probe import elaborate

__all__ = ["AxiSpec", "FreeSystem", "FreeSystemAxi"]


class FreeSystem(wiring.Component):
    """The ports of ``system`` (an :class:`~hybrid_rrt.gateware.system.RrtSystem`), every
    output free (``AnySeq``) in every cycle; its Python properties are ``system``'s."""

    def __init__(self, system):
        self._real = None  # no delegation while the ports are made
        super().__init__(system.signature)
        self._real = system

    def __getattr__(self, name):
        real = self.__dict__.get("_real")
        if name.startswith("_") or real is None:
            raise AttributeError(name)
        return getattr(real, name)

    def elaborate(self, platform):
        m = Module()
        for _path, member, value in self.signature.flatten(self):
            if member.flow == wiring.Out:
                v = value.as_value() if hasattr(value, "as_value") else value
                m.d.comb += v.eq(AnySeq(len(v)))
        return m


class FreeSystemAxi(RrtAxiLite):
    """An :class:`RrtAxiLite` in front of a :class:`FreeSystem`."""

    def __init__(self, plan, **kwargs):
        super().__init__(plan, **kwargs)
        self._system = FreeSystem(self._system)


def _hold(m, valid, ready, payload, name):
    stalled = Signal(name=f"{name}_stalled")
    held = Signal(len(payload), name=f"{name}_held")
    m.d.sync += [stalled.eq(valid & ~ready), held.eq(payload)]
    with m.If(stalled):
        m.d.comb += Assert(valid & (payload == held), "VALID held until READY")


def _master_channel(m, valid, ready, payloads, name):
    """A master's request channel: VALID and payloads change only when free."""
    v = Signal(name=f"{name}_v")
    regs = [Signal(len(p), name=f"{name}_p{i}") for i, p in enumerate(payloads)]
    m.d.comb += [valid.eq(v)] + [p.eq(r) for p, r in zip(payloads, regs)]
    with m.If(~valid | ready):
        m.d.sync += [v.eq(AnySeq(1))] + [r.eq(AnySeq(len(r))) for r in regs]
    return valid & ready


def _count(m, event, bits, name):
    c = Signal(bits, name=name)
    with m.If(event):
        m.d.sync += c.eq(c + 1)
    return c


def _one_of(word, words):
    return Cat(*(word == w for w in sorted(set(words)))).any()


class AxiSpec(Elaboratable):
    """``dut``: a :class:`FreeSystemAxi` (its system's outputs free)."""

    def __init__(self, dut):
        self.dut = dut

    def elaborate(self, platform):
        m = Module()
        dut = self.dut
        probed = elaborate(dut, platform)
        m.submodules.dut = probed.fragment
        regs = dut.regs
        sysm = dut.system
        a = regs.addr_bits

        aw = _master_channel(
            m, dut.s_axi_awvalid, dut.s_axi_awready, [dut.s_axi_awaddr, dut.s_axi_awprot], "aw"
        )
        w = _master_channel(
            m, dut.s_axi_wvalid, dut.s_axi_wready, [dut.s_axi_wdata, dut.s_axi_wstrb], "w"
        )
        ar = _master_channel(
            m, dut.s_axi_arvalid, dut.s_axi_arready, [dut.s_axi_araddr, dut.s_axi_arprot], "ar"
        )
        m.d.comb += [
            dut.s_axi_bready.eq(AnySeq(1)),
            dut.s_axi_rready.eq(AnySeq(1)),
            dut.ext_start.eq(AnySeq(1)),
        ]
        b = dut.s_axi_bvalid & dut.s_axi_bready
        r = dut.s_axi_rvalid & dut.s_axi_rready

        # 1. one response per request
        n_aw, n_w, n_b = (_count(m, e, 3, k) for e, k in ((aw, "n_aw"), (w, "n_w"), (b, "n_b")))
        n_ar, n_r = _count(m, ar, 3, "n_ar"), _count(m, r, 3, "n_r")
        out_aw, out_w, out_ar = (n_aw - n_b)[:3], (n_w - n_b)[:3], (n_ar - n_r)[:3]
        m.d.comb += [
            Assert(out_aw <= 1, "at most one write address outstanding"),
            Assert(out_w <= 1, "at most one write data outstanding"),
            Assert(out_ar <= 1, "at most one read outstanding"),
        ]
        with m.If(dut.s_axi_bvalid):
            m.d.comb += Assert((out_aw == 1) & (out_w == 1), "BVALID answers a write")
        with m.If(dut.s_axi_rvalid):
            m.d.comb += Assert(out_ar == 1, "RVALID answers a read")

        # proof invariants: the outstanding requests are the slave's held ones
        aw_full, w_full = probed.signal("aw_full"), probed.signal("w_full")
        idle = probed.in_state("read", "IDLE")
        m.d.comb += [
            Assert(out_aw == (aw_full | dut.s_axi_bvalid), "invariant: AW held"),
            Assert(out_w == (w_full | dut.s_axi_bvalid), "invariant: W held"),
            Assert(
                ~(dut.s_axi_bvalid & (aw_full | w_full)), "invariant: nothing held while BVALID"
            ),
            Assert(out_ar == ~idle, "invariant: a read in progress"),
            Assert(
                dut.s_axi_rvalid == probed.in_state("read", "RESP"), "invariant: RVALID in RESP"
            ),
        ]

        # 2. bounded response
        w_wait = Signal(2)
        with m.If((out_aw == 1) & (out_w == 1) & ~dut.s_axi_bvalid & ~aw & ~w):
            m.d.sync += w_wait.eq(w_wait + 1)
        with m.Else():
            m.d.sync += w_wait.eq(0)
        r_wait = Signal(2)
        with m.If((out_ar == 1) & ~dut.s_axi_rvalid & ~ar):
            m.d.sync += r_wait.eq(r_wait + 1)
        with m.Else():
            m.d.sync += r_wait.eq(0)
        m.d.comb += [
            Assert(w_wait <= 1, "BVALID within 2 cycles of a write"),
            Assert(r_wait <= 1, "RVALID within 2 cycles of a read"),
        ]

        # 3. held until READY
        _hold(m, dut.s_axi_bvalid, dut.s_axi_bready, dut.s_axi_bresp, "B")
        _hold(m, dut.s_axi_rvalid, dut.s_axi_rready, Cat(dut.s_axi_rdata, dut.s_axi_rresp), "R")

        # 4. responses, from the register map
        wr_addr = Signal(a)
        rd_addr = Signal(a)
        with m.If(aw):
            m.d.sync += wr_addr.eq(dut.s_axi_awaddr)
        with m.If(ar):
            m.d.sync += rd_addr.eq(dut.s_axi_araddr)
        cfg_words = [
            regs.config_address(k, f["name"]) >> 2
            for k in range(regs.n)
            for f in regs.config_fields
        ]
        always = [REGISTERS["CONTROL"] >> 2, REGISTERS["STATUS"] >> 2]
        refusable = [REGISTERS["TARGET"] >> 2] + cfg_words
        wword = wr_addr[2:]
        locked = sysm.busy | sysm.start  # configuration writes are refused
        refused = _one_of(wword, refusable) & locked
        w_ok = _one_of(wword, always) | (_one_of(wword, refusable) & ~locked)
        # the response expected, as of the cycle before BVALID rises (the write's cycle)
        exp_b, was_refused = Signal(2), Signal()
        with m.If(~dut.s_axi_bvalid):
            m.d.sync += [exp_b.eq(Mux(w_ok, OKAY, SLVERR)), was_refused.eq(refused)]
        with m.If(dut.s_axi_bvalid):
            m.d.comb += Assert(
                dut.s_axi_bresp == exp_b,
                "a write answers SLVERR exactly if unmapped, read-only or refused",
            )
        rword = rd_addr[2:]
        in_window = rd_addr[a - 1]
        sh = regs.rm_stride.bit_length() - 1
        slot = rd_addr[sh : a - 1]
        field = rd_addr[2:sh]
        r_ok = Signal()
        m.d.comb += r_ok.eq(
            (in_window & (slot < regs.depth) & (field < len(regs.record_fields)))
            | (
                ~in_window
                & (_one_of(rword, [v >> 2 for v in REGISTERS.values()]) | _one_of(rword, cfg_words))
            )
        )
        with m.If(dut.s_axi_rvalid):
            m.d.comb += Assert(
                dut.s_axi_rresp == Mux(r_ok, OKAY, SLVERR),
                "a read answers SLVERR exactly if unmapped",
            )
            with m.If(~in_window & (rword == REGISTERS["ID"] >> 2)):
                m.d.comb += Assert(dut.s_axi_rdata == ID_VALUE, "ID reads its value")
        # proof invariants: the addresses held are the slave's
        with m.If(aw_full):
            m.d.comb += Assert(wr_addr == probed.signal("aw_addr"), "invariant: AWADDR held")
        with m.If(~idle):
            m.d.comb += Assert(rd_addr == probed.signal("rd_addr"), "invariant: ARADDR held")
        b_prev, r_prev = Signal(), Signal()
        m.d.sync += [b_prev.eq(dut.s_axi_bvalid), r_prev.eq(dut.s_axi_rvalid)]
        b_rise = dut.s_axi_bvalid & ~b_prev
        r_rise = dut.s_axi_rvalid & ~r_prev

        # covers
        soft = probed.signal("soft")
        m.d.comb += [
            Cover(soft & dut.s_axi_rvalid & (out_aw == 1) & (out_w == 1)),
            Cover(b_rise & was_refused),
            Cover(b_rise & (exp_b == SLVERR) & ~was_refused),
            Cover(r_rise & ~r_ok),
            Cover(r_rise & r_ok & in_window),
            Cover(b_rise & dut.s_axi_bready & r_rise & dut.s_axi_rready),
        ]
        return m

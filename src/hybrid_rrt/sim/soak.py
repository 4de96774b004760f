"""Soak of a write network: millions of records, stimulus and scoreboard in the HDL.

A cocotb testbench that drives 16 producers cycle by cycle in Python reaches a few thousand
cycles per second; 10^6 records need about 10^6 cycles per network. :class:`SoakHarness` puts
the producers and the scoreboard into the simulated design around a
:class:`~hybrid_rrt.gateware.system.WriteNetwork`, so the testbench (``tb_soak``) only starts
it and waits (``Timer``, no Python per cycle) and reads the counters at the end.

* **Producers** (one per input): a 32-bit Galois LFSR each, seeded at ``start`` from the
  ``seed`` input. Every 256 cycles a producer draws a mode (offers with probability 1/16, 1/2,
  9/10 or 1 per idle cycle: idle gaps, bursts, and all at once). A producer raises ``valid``
  with the record ``(core << 26) | seq`` and holds both until the transfer (the stream rule),
  ``quota`` records in all. With ``saturate`` high every producer offers in every cycle (no
  idle gaps): with no stall the records per cycle are the network's saturation throughput.
* **Backpressure**: the roadmap is the consumer and refuses by its target. With probability
  ``stall / 256`` per cycle a stall of 1-16 cycles starts in which ``target`` equals the
  current count, so the arbiter grants nothing and the tree and FIFOs back up.
* **Restart**: the roadmap holds at most ``depth`` records; when its count reaches ``depth``
  (it then grants nothing) the harness pulses ``clear`` for one cycle (the arbiter grants
  nothing in a clear cycle) and the next fill starts. The network itself is not reset, so
  records in the tree carry over from fill to fill.
* **Scoreboard**, per core, on what the roadmap's banks store (``w_en`` of a bank that is not
  full, with its data): each record of core ``k`` must arrive on ``k``'s port, and its
  sequence number must be the next one expected. An arrival is counted as ``in_order``,
  ``ahead`` (a higher number: records before it are missing, lost or reordered) or ``behind``
  (a lower one: a repeat or a late record). ``misrouted`` counts records on a port their core
  does not use.
* **Load**: ``busy_cycles`` counts the cycles in which every producer still has records to
  send and ``busy_stores`` the records stored in them: their ratio is the network's rate
  under that load (with ``saturate`` and no stall, its saturation throughput), unlike the
  whole run's, which ends with the slowest inputs alone.
* **Stream-rule monitor** on every roadmap input (the network's outputs: the tree's and the
  combinatorial inputs): a payload that waited for ``ready`` must be offered again, unchanged,
  in the next cycle; ``rule_errors`` counts the cycles that break it.
* **Mutants** (the ``mutant`` input, for tests that the scoreboard can fail): 1 makes core 0
  skip one sequence number at ``quota // 2`` (a dropped record), 2 makes it offer one record
  twice (a duplicate), 3 makes it flip the low bit of its payload in random cycles, also while
  it waits for ``ready`` (a stream-rule break, seen by the monitor where core 0 feeds the
  roadmap directly, as in the combinatorial and hybrid networks).

``cycles`` counts every cycle since ``start``; ``last_store`` is the cycle count at the last
record stored, the soak's length (the testbench polls in chunks and stops later).

The checks cover the network's delivery into the roadmap's banks; the banks' addressing and
read-back are proved by the roadmap contract (:mod:`hybrid_rrt.formal.roadmap`).
"""

from amaranth import Cat, Const, Module, Mux, Signal, unsigned
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

__all__ = ["CORE_BITS", "SEQ_BITS", "TOP", "SoakHarness", "soak_build"]

SEQ_BITS = 26
CORE_BITS = 6
TOP = "soak_harness"
_TAPS = 0x80200003  # x^32 + x^22 + x^2 + x + 1: a maximal-length LFSR
_MODE_THRESHOLDS = (16, 128, 230, 256)  # offer probability per idle cycle, in 1/256


def _lfsr_next(s):
    return (s >> 1) ^ Mux(s[0], Const(_TAPS, 32), Const(0, 32))


class SoakHarness(wiring.Component):
    """Producers, backpressure, restarts and a per-core scoreboard around a write network of
    ``n`` inputs, ``comb`` of them combinatorial, a roadmap of ``depth`` records."""

    def __init__(self, n, comb=(), *, depth=1024, fifo_depth=16):
        from ..gateware.system import WriteNetwork

        if not 1 <= n < 2**CORE_BITS:
            raise ValueError(f"A soak has 1 to {2**CORE_BITS - 1} inputs, not {n}")
        self._n = n
        self._net = WriteNetwork(
            unsigned(SEQ_BITS + CORE_BITS), n, comb=comb, depth=depth, fifo_depth=fifo_depth
        )
        self._depth = depth
        # core -> roadmap port
        ports = {k: i for i, k in enumerate(self._net.comb)}
        for k in self._net.hier:
            ports[k] = len(self._net.comb)
        self.port_of = tuple(ports[k] for k in range(n))
        members = {
            "start": In(1),
            "seed": In(32),
            "quota": In(32),
            "stall": In(8),
            "saturate": In(1),
            "mutant": In(2),
            "finished": Out(1),
            "cycles": Out(40),
            "last_store": Out(40),
            "fills": Out(32),
            "stall_cycles": Out(40),
            "busy_cycles": Out(40),
            "busy_stores": Out(40),
            "misrouted": Out(32),
            "rule_errors": Out(32),
        }
        for k in range(n):
            for what in ("sent", "issued", "received", "in_order", "ahead", "behind"):
                members[f"{what}_{k}"] = Out(32)
        super().__init__(members)

    @property
    def network(self):
        return self._net

    def elaborate(self, platform):
        m = Module()
        m.submodules.net = net = self._net
        n, depth = self._n, self._depth
        started = Signal()
        m.d.sync += started.eq(started | self.start)
        at = Signal(32)
        m.d.comb += at.eq(self.quota >> 1)
        epoch = Signal(8)
        m.d.sync += epoch.eq(epoch + started)

        done_all = []
        for k in range(n):
            lfsr = Signal(32, name=f"lfsr{k}", init=1)
            mode = Signal(2, name=f"mode{k}")
            valid = Signal(name=f"valid{k}")
            seq = Signal(SEQ_BITS, name=f"seq{k}")
            sent = getattr(self, f"sent_{k}")
            twice = Signal(name=f"twice{k}")
            inp = net.i[k]
            core0 = k == 0
            salt = (0x9E3779B9 * (k + 1)) & 0xFFFFFFFF
            with m.If(~started):
                m.d.sync += lfsr.eq((self.seed ^ salt) | 1)
            with m.Else():
                m.d.sync += lfsr.eq(_lfsr_next(lfsr))
            with m.If(epoch == 0):
                m.d.sync += mode.eq(lfsr[16:18])
            thr = Signal(9, name=f"thr{k}")
            with m.Switch(mode):
                for i, t in enumerate(_MODE_THRESHOLDS):
                    with m.Case(i):
                        m.d.comb += thr.eq(t)
            with m.If(self.saturate):
                m.d.comb += thr.eq(256)  # draw is then always true: an offer every cycle
            draw = Signal(name=f"draw{k}")
            m.d.comb += draw.eq(lfsr[8:16] < thr)
            shown = Signal(SEQ_BITS, name=f"shown{k}")
            m.d.comb += shown.eq(seq)
            if core0:
                with m.If((self.mutant == 3) & lfsr[20]):
                    m.d.comb += shown.eq(seq ^ 1)  # payload changes while waiting
            m.d.comb += [inp.valid.eq(valid), inp.payload.eq(Cat(shown, Const(k, CORE_BITS)))]
            xfer = valid & inp.ready
            step = Signal(2, name=f"step{k}")
            m.d.comb += step.eq(1)
            if core0:
                with m.If((self.mutant == 1) & (seq == at[:SEQ_BITS])):
                    m.d.comb += step.eq(2)  # a record never offered
                with m.If((self.mutant == 2) & (seq == at[:SEQ_BITS]) & ~twice):
                    m.d.comb += step.eq(0)  # the same record again
            with m.If(started):
                with m.If(xfer):
                    m.d.sync += [
                        sent.eq(sent + 1),
                        seq.eq(seq + step),
                        valid.eq((sent + 1 < self.quota) & draw),
                    ]
                    if core0:
                        with m.If(step == 0):
                            m.d.sync += twice.eq(1)
                with m.Elif(~valid):
                    m.d.sync += valid.eq((sent < self.quota) & draw)
            m.d.comb += getattr(self, f"issued_{k}").eq(seq)
            done_all.append((sent >= self.quota) & ~valid)
        m.d.comb += self.finished.eq(started & Cat(*done_all).all())

        # backpressure and restarts through the roadmap's target and clear
        g = Signal(32, init=0xACE1)
        with m.If(~started):
            m.d.sync += g.eq(self.seed ^ 0x5BD1E995 | 2)
        with m.Else():
            m.d.sync += g.eq(_lfsr_next(g))
        stall_left = Signal(5)
        with m.If(stall_left != 0):
            m.d.sync += stall_left.eq(stall_left - 1)
        with m.Elif(started & (g[0:8] < self.stall)):
            m.d.sync += stall_left.eq(g[8:12] + 1)
        restart = Signal()
        m.d.comb += restart.eq(net.count >= depth)
        m.d.comb += [
            net.clear.eq(restart),
            net.target.eq(Mux((stall_left != 0) & ~restart, net.count, depth)),
            net.r_addr.eq(0),
        ]
        m.d.sync += [
            self.fills.eq(self.fills + restart),
            self.stall_cycles.eq(self.stall_cycles + (stall_left != 0)),
            self.cycles.eq(self.cycles + started),
        ]

        # scoreboard on the banks' writes, and the stream rule on the roadmap's inputs
        rm = net.roadmap
        mem = rm.memory
        bad_route = []
        for p in range(net.ports):
            data = mem.w_data[p]
            stored = mem.w_en[p] & ~mem.full[p]
            core = data[SEQ_BITS:]
            mine = [k for k in range(n) if self.port_of[k] == p]
            bad_route.append(stored & ~Cat(*(core == k for k in mine)).any())
            s = rm.i[p]
            waited = Signal(name=f"waited{p}")
            held = Signal(SEQ_BITS + CORE_BITS, name=f"held{p}")
            m.d.sync += [waited.eq(s.valid & ~s.ready), held.eq(s.payload)]
            with m.If(waited & (~s.valid | (s.payload != held))):
                m.d.sync += self.rule_errors.eq(self.rule_errors + 1)
            for k in mine:
                expect = Signal(SEQ_BITS, name=f"expect{k}")
                seqv = data[:SEQ_BITS]
                with m.If(stored & (core == k)):
                    rec = getattr(self, f"received_{k}")
                    m.d.sync += rec.eq(rec + 1)
                    with m.If(seqv == expect):
                        m.d.sync += [
                            expect.eq(expect + 1),
                            getattr(self, f"in_order_{k}").eq(getattr(self, f"in_order_{k}") + 1),
                        ]
                    with m.Elif(seqv > expect):
                        m.d.sync += [
                            expect.eq(seqv + 1),
                            getattr(self, f"ahead_{k}").eq(getattr(self, f"ahead_{k}") + 1),
                        ]
                    with m.Else():
                        m.d.sync += getattr(self, f"behind_{k}").eq(
                            getattr(self, f"behind_{k}") + 1
                        )
        stores = [mem.w_en[p] & ~mem.full[p] for p in range(net.ports)]
        with m.If(Cat(*stores).any()):
            m.d.sync += self.last_store.eq(self.cycles + 1)
        # while every producer still has records to send: the network's rate under full load
        busy = Signal()
        m.d.comb += busy.eq(
            started & Cat(*(getattr(self, f"sent_{k}") < self.quota for k in range(n))).all()
        )
        with m.If(busy):
            m.d.sync += [
                self.busy_cycles.eq(self.busy_cycles + 1),
                self.busy_stores.eq(self.busy_stores + sum(s.as_unsigned() for s in stores)),
            ]
        if len(bad_route) > 1:
            nbad = sum(b.as_unsigned() for b in bad_route)
        else:
            nbad = bad_route[0]
        m.d.sync += self.misrouted.eq(self.misrouted + nbad)
        return m


def soak_build(n, comb, *, sim, depth=1024, fifo_depth=16, opt="fast-run"):
    """Build a :class:`SoakHarness`; returns ``(Build, harness)``."""
    from . import build, emit_verilog

    h = SoakHarness(n, comb, depth=depth, fifo_depth=fifo_depth)
    return build(emit_verilog(h, TOP), TOP, sim=sim, opt=opt, tag=f"n{n}c{len(comb)}"), h

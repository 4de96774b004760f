"""Building blocks of the stream specs: tagged producers, a scoreboard, a stream-rule monitor.

Records in a spec are :func:`tagged_layout` structs: ``tag`` (the producer), ``seq`` (its
sequence number: the producer's count of transfers so far, modulo ``2 ** seq_bits``) and ``data``
(free bits). With these, "delivered exactly once and in order" is checked by counting:

* :func:`producer` drives a stream with the stream rules (``valid`` and ``payload`` are
  registers that change only after a transfer, or while ``valid`` is low), ``valid`` raised at
  will (``AnySeq``), ``seq`` its transfer count, ``data`` free except for the *watched* record.
* :class:`Scoreboard` counts each tag's transfers at the output and asserts that every output
  record carries the next ``seq`` of its tag (so no record of a tag is lost, duplicated or
  reordered before a later one of the same tag comes out), that its tag is a producer's, and that
  the watched record (``AnyConst`` tag and ``seq``, so the proof holds for every record) carries
  the ``data`` it went in with.
* :func:`stream_rule` asserts the stream rule on a design's output: once ``valid`` is high
  without ``ready``, ``valid`` and ``payload`` hold in the next cycle.
"""

from amaranth import Signal, unsigned
from amaranth.asserts import AnyConst, AnySeq
from amaranth.hdl import Assert, Assume
from amaranth.lib import data

__all__ = ["Scoreboard", "Watch", "producer", "stream_rule", "tagged_layout"]


def tagged_layout(tag_bits, seq_bits, data_bits):
    return data.StructLayout(
        {"tag": unsigned(tag_bits), "seq": unsigned(seq_bits), "data": unsigned(data_bits)}
    )


class Watch:
    """The watched record: any tag, any sequence number, any data (``AnyConst``), so a property
    proved of it holds for every record."""

    def __init__(self, layout):
        fields = dict(layout)
        self.tag = AnyConst(fields["tag"].shape)
        self.seq = AnyConst(fields["seq"].shape)
        self.data = AnyConst(fields["data"].shape)


def producer(m, stream, *, tag, watch, valid=None, name):
    """Drive ``stream`` (a design's input, its ``payload`` a :func:`tagged_layout`) as producer
    ``tag``. ``valid`` (default ``AnySeq(1)``) is what ``valid`` becomes when free to change.
    Returns ``sent``, the producer's transfer count (``seq`` of its next record)."""
    layout = stream.payload.shape()
    fields = dict(layout)
    sent = Signal(fields["seq"].shape, name=f"{name}_sent")
    valid_r = Signal(name=f"{name}_valid")
    data_r = Signal(fields["data"].shape, name=f"{name}_data")
    free_data = AnySeq(fields["data"].shape)
    want = AnySeq(1) if valid is None else valid
    m.d.comb += [
        stream.valid.eq(valid_r),
        stream.payload.tag.eq(tag),
        stream.payload.seq.eq(sent),
        stream.payload.data.eq(data_r),
    ]
    with m.If(stream.valid & stream.ready):
        m.d.sync += sent.eq(sent + 1)
    with m.If(~stream.valid | stream.ready):
        m.d.sync += [valid_r.eq(want), data_r.eq(free_data)]
    # the watched record enters with the watched data
    with m.If(stream.valid & (watch.tag == tag) & (sent == watch.seq)):
        m.d.comb += Assume(data_r == watch.data)
    return sent


class Scoreboard:
    """Checks an output stream of tagged records from ``tags`` producers; ``got[t]`` counts
    tag ``t``'s records delivered."""

    def __init__(self, m, stream, *, tags, watch, name="out"):
        layout = stream.payload.shape()
        fields = dict(layout)
        self.got = [Signal(fields["seq"].shape, name=f"{name}_got{t}") for t in range(tags)]
        self.fire = Signal(name=f"{name}_fire")
        p = stream.payload
        m.d.comb += self.fire.eq(stream.valid & stream.ready)
        with m.If(self.fire):
            if tags < 1 << fields["tag"].width:
                m.d.comb += Assert(p.tag < tags, "the output tag is a producer's")
            for t in range(tags):
                with m.If(p.tag == t):
                    m.d.comb += Assert(
                        p.seq == self.got[t], "each tag's records come out once each, in order"
                    )
                    m.d.sync += self.got[t].eq(self.got[t] + 1)
            with m.If((p.tag == watch.tag) & (p.seq == watch.seq)):
                m.d.comb += Assert(p.data == watch.data, "a record's data is kept")


def stream_rule(m, stream, *, name):
    """Assert the stream rule on ``stream`` (driven by the design): a record offered and not
    taken is offered again, unchanged, in the next cycle."""
    stalled = Signal(name=f"{name}_stalled")
    held = Signal.like(stream.payload, name=f"{name}_held")
    m.d.sync += [stalled.eq(stream.valid & ~stream.ready), held.eq(stream.payload)]
    with m.If(stalled):
        m.d.comb += Assert(
            stream.valid & (stream.payload.as_value() == held.as_value()),
            "valid and payload held until ready",
        )
    return stalled

"""A pipelined CORDIC shared by a cluster of cores (gateware of :mod:`hybrid_rrt.model.cordic`).

An RRT core needs a CORDIC operation only now and then (a 2-D extension is two operations per
sample of about 42 cycles), so a core's own iterative unit idles most of the time while its
barrel shifters and adders cost the most LUTs of the extender. Here ``ports`` cores share one
unit that starts an operation every cycle:

* **arbitrate** (1 cycle): a round-robin grant among the requesting ports (the one after the
  last granted first, so no port waits more than ``ports - 1`` grants), the granted request
  multiplexed and registered with its port number;
* **load** (1 cycle): the request folded into the right half plane (vectoring: rotate by pi;
  rotation: fold theta by pi), registered. Grant and fold in one cycle were the longest path
  of the unit (21 cells for 16 ports); apart they are shorter than a stage of two
  micro-rotations;
* **micro-rotations**: ``per_stage`` of them per pipeline stage, each shift a fixed wiring
  (stage ``i`` shifts by ``i``: no barrel shifter);
* **round** (1 cycle): ``round_shift`` of x, y and z, the angle wrapped into [-pi, pi],
  registered; the response goes to the port that asked, valid for one cycle.

So an operation takes ``3 + iterations / per_stage`` cycles from the request's transfer to its
response (:attr:`PipelinedCordic.latency`), and nothing stalls: every stage moves every cycle.
The results are the model's bits, as :class:`~.cordic.CordicUnit`'s.
"""

from __future__ import annotations

from amaranth import Cat, Const, Module, Mux, Signal, signed
from amaranth.lib import wiring
from amaranth.lib.wiring import In

from ..checks import check_int
from ..fixed import ANGLE, HALF_PI
from ..model.cordic import Cordic
from .cordic import VECTOR, micro_rotation, wrap_angle
from .cordic_port import CordicPort
from .round_robin import clusters, granted, round_robin

__all__ = ["PipelinedCordic", "CLUSTER_OPERATIONS", "default_cordic_share", "cordic_clusters"]

#: CORDIC operations per extension that the cores of one shared CORDIC issue together, unless
#: chosen otherwise (:func:`default_cordic_share`).
CLUSTER_OPERATIONS = 32


def default_cordic_share(kinematics) -> int:
    """Cores per shared CORDIC in a system unless chosen otherwise: :data:`CLUSTER_OPERATIONS`
    over the robot's CORDIC operations per extension (``kinematics.cordic_ops``), at most 64.

    That is 16 cores for differential drive (2 operations) and 8 for the 3-D robots (4): a
    cluster then issues about 0.8 operations per cycle at the N = 64 tree size. Measured on
    the N = 64 hybrid (Map 1, ``bench/results/core/shares/``): 16 differential cores per
    CORDIC cost 0.6 % more cycles than 8 for 5,044 LUT less; 16 quad-copter cores cost 21 %
    more cycles (10,658 against 8,828: the pipeline is full)."""
    return min(64, CLUSTER_OPERATIONS // max(1, kinematics.cordic_ops))


def cordic_clusters(n: int, share: int) -> tuple[tuple[int, ...], ...]:
    """How ``n`` cores share CORDICs: consecutive groups of ``share`` cores (the last one
    smaller), a tuple of tuples of core indices. A group of one keeps its own iterative
    CORDIC."""
    return clusters(n, share, "CORDIC share")


class PipelinedCordic(wiring.Component):
    """A CORDIC pipeline serving ``ports`` :class:`~.cordic_port.CordicPort` requesters.

    Parameters
    ----------
    cordic : Cordic
    input_bits : int
        Vectoring inputs satisfy ``|x|, |y| < 2**input_bits``.
    ports : int
        Requesters, 1 to 64.
    per_stage : int
        Micro-rotations per pipeline stage, 1 or 2 (``iterations`` must be a multiple).

    Members
    -------
    port : In(CordicPort.Signature).array(ports)
    """

    def __init__(
        self, cordic: Cordic | None = None, *, input_bits: int = 17, ports: int, per_stage: int = 2
    ) -> None:
        cordic = cordic if cordic is not None else Cordic()
        if not isinstance(cordic, Cordic):
            raise TypeError(f"CORDIC must be a Cordic, not {cordic!r}")
        ports = check_int(ports, "Ports", lo=1, hi=64)
        per_stage = check_int(per_stage, "Micro-rotations per stage")
        if per_stage not in (1, 2):
            raise ValueError(f"Micro-rotations per stage must be 1 or 2, not {per_stage!r}")
        if cordic.iterations % per_stage:
            raise ValueError(
                f"Iterations ({cordic.iterations}) must be a multiple of the "
                f"micro-rotations per stage ({per_stage})"
            )
        input_bits = check_int(input_bits, "Input bits", lo=1, hi=cordic.input_bits)
        self._cordic = cordic
        self._input_bits = input_bits
        self._ports = ports
        self._per_stage = per_stage
        super().__init__(
            {
                "port": In(CordicPort.Signature(cordic, input_bits)).array(ports),
            }
        )

    @property
    def cordic(self):
        return self._cordic

    @property
    def ports(self):
        return self._ports

    @property
    def latency(self):
        """Cycles from a request's transfer to its response."""
        return 3 + self._cordic.iterations // self._per_stage

    def elaborate(self, platform):
        m = Module()
        c = self._cordic
        g = c.guard
        k = self._ports
        xy_w, z_w = c.xy_width(self._input_bits), c.z_width
        tag_w = max(1, (k - 1).bit_length())
        pi_g = Const(c.pi_internal, signed(z_w))

        # -- arbitrate: round robin, the first requester at or after the turn --------------------
        valid = Signal(k)
        m.d.comb += valid.eq(Cat(p.req.valid for p in self.port))
        grant, tag = round_robin(m, valid, valid.any())  # a request is taken every cycle
        for i in range(k):
            m.d.comb += self.port[i].req.ready.eq(grant[i])

        # the granted request: AND-OR of the payloads
        layout = CordicPort.request_layout(c, self._input_bits)
        req = Signal(layout)
        req_v = Signal()
        req_tag = Signal(tag_w)
        m.d.sync += [
            req.as_value().eq(granted(grant, (p.req.payload.as_value() for p in self.port))),
            req_v.eq(valid.any()),
            req_tag.eq(tag),
        ]

        # -- load: fold into the right half plane (as CordicUnit) ----------------------------------
        a, b = req.a, req.b
        theta = b[: ANGLE.width].as_signed()
        vec = req.mode == VECTOR
        neg = a < 0
        hi = theta > HALF_PI
        lo = theta < -HALF_PI
        flip = Mux(vec, neg, hi | lo)
        x_load = Signal(signed(xy_w))
        m.d.comb += x_load.eq(Mux(vec, a << g, a))
        stage_v = Signal(name="v0")
        stage_tag = Signal(tag_w, name="tag0")
        x = Signal(signed(xy_w), name="x0")
        y = Signal(signed(xy_w), name="y0")
        z = Signal(signed(z_w), name="z0")
        mode = Signal(name="mode0")
        m.d.sync += [
            stage_v.eq(req_v),
            stage_tag.eq(req_tag),
            mode.eq(req.mode),
            x.eq(Mux(flip, -x_load, x_load)),
            y.eq(Mux(vec, Mux(neg, -b, b) << g, 0)),
            z.eq(
                Mux(
                    vec,
                    Mux(neg, Mux(b >= 0, pi_g, -pi_g), 0),
                    (theta << g) + Mux(hi, -pi_g, Mux(lo, pi_g, 0)),
                )
            ),
        ]

        # -- micro-rotations, `per_stage` per register stage ---------------------------------------
        for s in range(c.iterations // self._per_stage):
            xs, ys, zs = x, y, z
            for u in range(self._per_stage):
                i = s * self._per_stage + u
                nx = Signal(signed(xy_w), name=f"x{s}_{u}")
                ny = Signal(signed(xy_w), name=f"y{s}_{u}")
                nz = Signal(signed(z_w), name=f"z{s}_{u}")
                at = Const(c.atan_table[i], signed(z_w))
                ex, ey, ez = micro_rotation(mode, xs, ys, zs, xs >> i, ys >> i, at)
                m.d.comb += [nx.eq(ex), ny.eq(ey), nz.eq(ez)]
                xs, ys, zs = nx, ny, nz
            v2 = Signal(name=f"v{s + 1}")
            t2 = Signal(tag_w, name=f"tag{s + 1}")
            x2 = Signal(signed(xy_w), name=f"x{s + 1}")
            y2 = Signal(signed(xy_w), name=f"y{s + 1}")
            z2 = Signal(signed(z_w), name=f"z{s + 1}")
            mode2 = Signal(name=f"mode{s + 1}")
            m.d.sync += [
                v2.eq(stage_v),
                t2.eq(stage_tag),
                mode2.eq(mode),
                x2.eq(xs),
                y2.eq(ys),
                z2.eq(zs),
            ]
            stage_v, stage_tag, mode, x, y, z = v2, t2, mode2, x2, y2, z2

        # -- round and answer ----------------------------------------------------------------------
        half = 1 << (g - 1)
        ang = Signal(signed(z_w - g + 1))
        m.d.comb += ang.eq((z + half) >> g)
        out = Signal(CordicPort.response_layout(c, self._input_bits))
        out_v = Signal()
        out_tag = Signal(tag_w)
        m.d.sync += [
            out_v.eq(stage_v),
            out_tag.eq(stage_tag),
            out.angle.eq(wrap_angle(ang)),
            out.x.eq((x + half) >> g),
            out.y.eq((y + half) >> g),
        ]
        for i in range(k):
            m.d.comb += [
                self.port[i].resp.valid.eq(out_v & (out_tag == i)),
                self.port[i].resp.payload.eq(out),
            ]
        return m

"""The RRT core: sampler, nearest search, kinematic extension, collision check, tree memory, and
a stream of node records (gateware of :class:`hybrid_rrt.model.RrtCore`).

The nearest search is the box method (:class:`~.boxtree.BoxTreeUnit`) or, for trees of up to
:data:`~.scantree.SCAN_MAX_CAPACITY` nodes, a scan of every node
(:class:`~.scantree.ScanTreeUnit`, ``search``): both find the model's exact nearest node, so
the records are the same and only the cycles and the area differ. Below, "the box tree" is
either unit: they have the same operations.

Two sides work at once on consecutive samples (the model's loop, pipelined):

* the **search side** owns the box tree: it links the node accepted last into the tree, takes
  the next sample from the sampler and queries its nearest node, then holds the result;
* the **extend side** takes a held result, extends (CORDIC), checks the edge on the map, and if
  it is free emits the node's record on ``nodes`` at once (waiting while it is not taken) and
  leaves the node in a one-node *pending* register for the search side to link.

So sample k+1 is searched while sample k is extended. A query starts only when every accepted
node is linked, so its result lacks at most the node accepted while it ran (node k): the box
tree *considers* that node: during the query when it can; when the result is already held as
the extension ends, the node is *probed* while its edge is checked (the outcome is applied only
if the edge is free); else right after the query. Node k has the
highest index, so it wins only if strictly closer, and the result is exactly the model's search
over the grown tree. The root is emitted first and linked before the first query. When
``capacity`` nodes are accepted the core stops with ``full``; ``stop`` ends a run before the
next extension. ``done`` stays high until the next ``start``. Backpressure on ``nodes`` stalls
the core: no record is dropped or reordered.

Cycles (Map 1, differential, CORDIC unroll 2, the N = 64 tree size of 157 nodes):
``hybrid-rrt bench core --n 64 --search box`` measures 43 per accepted node with the box search
(the two sides about equally busy), ``--search scan`` 46 (the scan reads a quarter of the tree
per cycle: the search side is the longer one).

Configuration (``config``) is read during the whole run and must be held stable while ``busy``.
The box grid, map, capacity and kinematics are elaboration parameters.
"""

from __future__ import annotations

from typing import Any, cast

from amaranth import Module, Mux, Signal, signed, unsigned
from amaranth.lib import data, stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..fixed import ANGLE, COORD
from ..maps.grid import OccupancyGrid
from ..model.core import MAX_CAPACITY, CoreConfig
from ..model.kinematics import Kinematics
from ..model.nearest import BoxGrid
from .boxtree import BoxTreeUnit
from .scantree import SEARCHES, ScanTreeUnit, default_search
from .collision import CollisionChecker
from .collision_port import CollisionPort, CollisionServer
from .cordic import DEFAULT_UNROLL
from .extend import Extender
from .handshake import Handshake
from .mapmem import MapMemory, MapPort
from .records import (
    bits_for,
    coord_bits_for,
    position_layout,
    record_layout,
    record_state_layout,
    state_layout,
)
from .sampler import Sampler

__all__ = ["RrtCore", "config_layout", "config_value"]


def config_layout(kinematics: Kinematics) -> data.StructLayout:
    """Run-time configuration of a core."""
    dims = kinematics.dims
    return data.StructLayout(
        {
            "seed": 32,
            "start": state_layout(kinematics),
            "lo": position_layout(dims),
            "hi": position_layout(dims),
            "goal": position_layout(dims),
            "goal_bias": 16,
            "step": signed(COORD.width),
            "max_turn": signed(ANGLE.width),
            "max_climb": signed(ANGLE.width),
            "max_gamma": signed(ANGLE.width),
        }
    )


def config_value(cfg: CoreConfig) -> dict[str, Any]:
    """The ``config`` value (a dict) of a model :class:`~hybrid_rrt.model.CoreConfig`."""
    k = cfg.kinematics
    p = k.params
    dims = k.dims
    return {
        "seed": cfg.seed,
        "start": dict(zip(k.fields, cfg.start)),
        "lo": list(cfg.region.lo),
        "hi": list(cfg.region.hi),
        "goal": list(cfg.goal) if cfg.goal is not None else [0] * dims,
        "goal_bias": cfg.goal_bias,
        "step": p["step"],
        "max_turn": p.get("max_turn", 0),
        "max_climb": p.get("max_climb", 0),
        "max_gamma": p.get("max_gamma", 0),
    }


class RrtCore(wiring.Component):
    """One RRT core.

    Parameters
    ----------
    kinematics : Kinematics
    grid : OccupancyGrid
        The map (its contents initialise the map memory when ``map_port`` is "internal").
    capacity : int
        Tree capacity.
    boxes : BoxGrid
        The finest box grid of the nearest search.
    core_id : int
        Written into every record.
    core_bits : int
        Width of the record's ``core`` field (default: enough for ``core_id``).
    unroll : int
        CORDIC micro-rotations per cycle (1 or 2).
    map_port : str
        "internal": the core owns a map memory; "external": it exposes ``map`` (a read port
        interface) so two cores can share one dual-port memory.
    cordic : str
        "internal": the core owns an iterative CORDIC; "external": it exposes ``cordic`` (a
        :class:`~.cordic_port.CordicPort` requester) so a cluster of cores can share one
        :class:`~.cordic_pipe.PipelinedCordic`.
    collision : str
        "internal": the core owns a collision checker (reading the map through ``map_port``);
        "external": it exposes ``collision`` (a :class:`~.collision_port.CollisionPort`
        requester) so cores can share one :class:`~.collision_port.CollisionServer`, and has
        no map (``map_port`` must be "external").
    instrument : bool
        Keep the box tree's read counters (for tests; they cost about 160 LUTs; box search
        only).
    search : str or None
        The nearest search: "box" (:class:`~.boxtree.BoxTreeUnit`, the box method) or "scan"
        (:class:`~.scantree.ScanTreeUnit`, every node read, four per cycle). Both give the
        model's exact nearest node, so the records are the same; the cycles and the area
        differ. None: :func:`~.scantree.default_search` of the capacity (the box search with
        ``instrument``).
    step : int or None
        The step (raw) when it is fixed at elaboration (a system with its configuration built
        in): the extender's prescale is a constant and ``config.step`` is ignored
        (:class:`~.extend.Extender`). None: ``config.step``.
    identity : str
        ``"built-in"`` (default): ``core_id`` and the box grid's origin are constants of the
        logic. ``"port"``: they are the inputs ``core_id`` and ``box_origin`` (box search
        only) instead, so every core of a system that differs from another only in them is
        the same design (:attr:`design_key`): a simulation converts and compiles it once
        (:func:`hybrid_rrt.sim.hdl.system_build`). The records are the same when the inputs
        hold the constants.

    Members
    -------
    config : In(config_layout)
    start : In(1), stop : In(1)
    busy, done, full : Out(1)
    nodes : Out(stream.Signature(record_layout))
    samples, rejections : Out(32)
        Counters of the current run.
    core_id : In(core_bits), box_origin : In(BoxTreeUnit.origin_layout) (only with
        ``identity="port"``; ``box_origin`` with the box search only)
        The core's number and its box grid's origin, held constant.
    map : Out(MapPort.Signature) (only with ``map_port="external"`` and ``collision="internal"``)
    cordic : Out(CordicPort.Signature) (only with ``cordic="external"``)
    collision : Out(CollisionPort.Signature) (only with ``collision="external"``)
    """

    def __init__(
        self,
        kinematics: Kinematics,
        grid: OccupancyGrid,
        *,
        capacity: int,
        boxes: BoxGrid,
        core_id: int = 0,
        core_bits: int | None = None,
        unroll: int = DEFAULT_UNROLL,
        map_port: str = "internal",
        cordic: str = "internal",
        instrument: bool = False,
        step: int | None = None,
        collision: str = "internal",
        search: str | None = None,
        identity: str = "built-in",
    ) -> None:
        if not isinstance(kinematics, Kinematics):
            raise TypeError(f"Kinematics must be a Kinematics, not {kinematics!r}")
        if not isinstance(grid, OccupancyGrid):
            raise TypeError(f"Map must be an OccupancyGrid, not {grid!r}")
        capacity = check_int(capacity, "Capacity", lo=1, hi=MAX_CAPACITY)
        core_id = check_int(core_id, "Core id", lo=0, hi=255)
        if core_bits is not None:
            core_bits = check_int(core_bits, "Core bits", lo=1)
        unroll = check_int(unroll, "Unroll")
        if map_port not in ("internal", "external"):
            raise ValueError(f"Map port must be internal or external, not {map_port!r}")
        if cordic not in ("internal", "external"):
            raise ValueError(f"CORDIC must be internal or external, not {cordic!r}")
        if collision not in ("internal", "external"):
            raise ValueError(f"Collision must be internal or external, not {collision!r}")
        if collision == "external" and map_port != "external":
            raise ValueError(
                "A core with an external collision checker reads no map: map port must be "
                f"external, not {map_port!r}"
            )
        if grid.ndim != kinematics.dims:
            raise ValueError(
                f"{kinematics.name} kinematics needs a {kinematics.dims}-D map, not {grid.ndim}-D"
            )
        if identity not in ("built-in", "port"):
            raise ValueError(f"Identity must be built-in or port, not {identity!r}")
        if search is None:
            search = "box" if instrument else default_search(capacity)
        if search not in SEARCHES:
            raise ValueError(f"Search must be box or scan, not {search!r}")
        if instrument and search != "box":
            raise ValueError("Only a box search has read counters (instrument)")
        grid.check_on_chip()
        core_bits = core_bits if core_bits is not None else max(1, core_id.bit_length())
        if not 0 <= core_id < 1 << core_bits:
            raise ValueError(f"Core id {core_id} does not fit {core_bits} bits")
        self._kin = kinematics
        self._grid = grid
        self._capacity = capacity
        self._boxes = boxes
        self._core_id = core_id
        self._core_bits = core_bits
        self._unroll = unroll
        self._map_port = map_port
        self._coord_bits = coord_bits_for(grid)
        self._index_bits = bits_for(capacity)
        self._search = search
        self._tree: BoxTreeUnit | ScanTreeUnit
        if search == "box":
            self._tree = BoxTreeUnit(
                kinematics,
                boxes=boxes,
                capacity=capacity,
                coord_bits=self._coord_bits,
                instrument=instrument,
                samples_inside=True,  # the sampler's samples lie in [0, 2**coord_bits)
                origin=identity,
            )
        else:
            self._tree = ScanTreeUnit(
                kinematics, capacity=capacity, coord_bits=self._coord_bits, samples_inside=True
            )
        self._ext = Extender(
            kinematics, input_bits=self._coord_bits + 1, unroll=unroll, cordic=cordic, step=step
        )
        # the core's own checker behind a one-port server: the same cycles as the checker's
        # handshake (a request is taken at once and answered as the check ends)
        self._col = CollisionServer(grid.shape, ports=1) if collision == "internal" else None
        self._map_addr_bits = CollisionChecker.map_addr_bits_for(grid.shape)
        members = {
            "config": In(config_layout(kinematics)),
            "start": In(1),
            "stop": In(1),
            "busy": Out(1),
            "done": Out(1),
            "full": Out(1),
            "nodes": Out(stream.Signature(self.record_layout)),
            "samples": Out(32),
            "rejections": Out(32),
        }
        if map_port == "external" and collision == "internal":
            members["map"] = Out(MapPort.Signature(self._map_addr_bits))
        if collision == "external":
            members["collision"] = Out(CollisionPort.Signature(kinematics.dims))
        if cordic == "external":
            members["cordic"] = Out(self._ext.signature.members["cordic"].signature)
        self._identity = identity
        if identity == "port":
            members["core_id"] = In(core_bits)
            if isinstance(self._tree, BoxTreeUnit):
                members["box_origin"] = In(self._tree.origin_layout)
        # everything the Verilog depends on: every parameter by name (a test ties the names
        # to the signature, so a new parameter cannot be left out), less what identity="port"
        # makes inputs (and the box grid of a search that has none)
        self._design_key = tuple(
            sorted(
                {
                    "kinematics": kinematics,
                    "grid": grid,
                    "capacity": capacity,
                    "boxes": None
                    if search != "box"
                    else (
                        boxes.shift,
                        boxes.dims,
                        boxes.origin if identity == "built-in" else None,
                    ),
                    "core_id": core_id if identity == "built-in" else None,
                    "core_bits": core_bits,
                    "unroll": unroll,
                    "map_port": map_port,
                    "cordic": cordic,
                    "instrument": bool(instrument),
                    "step": step,
                    "collision": collision,
                    "search": search,
                    "identity": None,  # what it changes is in boxes and core_id
                }.items()
            )
        )
        super().__init__(members)

    @classmethod
    def from_config(cls, cfg: CoreConfig, **kwargs: Any) -> RrtCore:
        """A core for a model :class:`CoreConfig` (its map, capacity, boxes, core id)."""
        if not isinstance(cfg, CoreConfig):
            raise TypeError(f"Config must be a CoreConfig, not {cfg!r}")
        kwargs.setdefault("core_id", cfg.core_id)
        return cls(
            cfg.kinematics,
            cfg.grid,
            capacity=cfg.capacity,
            boxes=cast(BoxGrid, cfg.boxes),
            **kwargs,
        )

    @property
    def kinematics(self):
        return self._kin

    @property
    def capacity(self):
        return self._capacity

    @property
    def search(self):
        return self._search

    @property
    def index_bits(self):
        return self._index_bits

    @property
    def core_bits(self):
        return self._core_bits

    @property
    def identity(self):
        return self._identity

    def identity_values(self):
        """With ``identity="port"``: the values the ``core_id`` and ``box_origin`` inputs must
        hold (this core's constants), by member name; empty with ``identity="built-in"``."""
        if self._identity != "port":
            return {}
        values = {"core_id": self._core_id}
        if "box_origin" in self.signature.members:
            layout = self.signature.members["box_origin"].shape
            values["box_origin"] = layout.const(list(self._boxes.origin))
        return values

    @property
    def design_key(self):
        """What this core's Verilog depends on (picklable): equal keys, the same Verilog.
        With ``identity="port"`` the core's number and box origin are not in it."""
        return self._design_key

    @property
    def coord_bits(self):
        """Bits of each position field of a record (:func:`~.records.coord_bits_for`)."""
        return self._coord_bits

    @property
    def map_addr_bits(self):
        return self._map_addr_bits

    @property
    def record_layout(self):
        return record_layout(
            self._kin,
            index_bits=self._index_bits,
            core_bits=self._core_bits,
            coord_bits=self._coord_bits,
        )

    def elaborate(self, platform):
        m = Module()
        kin = self._kin
        dims = kin.dims
        cfg = self.config
        m.submodules.sampler = smp = Sampler(dims, coord_bits=self._coord_bits)
        m.submodules.tree = tree = self._tree
        if "box_origin" in self.signature.members:
            m.d.comb += tree.origin.eq(self.box_origin)
        m.submodules.ext = ext = self._ext
        if "cordic" in self.signature.members:
            wiring.connect(m, wiring.flipped(self.cordic), ext.cordic)
        if self._col is None:
            col = self.collision
        else:
            m.submodules.col = server = self._col
            col = wiring.flipped(server.port[0])
            if self._map_port == "internal":
                m.submodules.mapmem = mapmem = MapMemory(self._grid)
                wiring.connect(m, server.map, mapmem.port0)
            else:
                wiring.connect(m, server.map, wiring.flipped(self.map))

        m.d.comb += [
            smp.seed.eq(cfg.seed),
            smp.lo.eq(cfg.lo),
            smp.hi.eq(cfg.hi),
            smp.goal.eq(cfg.goal),
            smp.goal_bias.eq(cfg.goal_bias),
            ext.step.eq(cfg.step),
            ext.max_turn.eq(cfg.max_turn),
            ext.max_climb.eq(cfg.max_climb),
            ext.max_gamma.eq(cfg.max_gamma),
        ]
        # Positions inside the core are held at the map's width (unsigned coord_bits, as a
        # record stores them): samples and accepted nodes lie in [0, 2**coord_bits). A probed
        # node outside the map is cut to that width too, but its outcome is applied only if its
        # edge is free, so only when it lies in the map.
        cb = self._coord_bits
        narrow_pos = data.ArrayLayout(unsigned(cb), dims)
        narrow_state = record_state_layout(kin, cb)
        fields = kin.fields

        def pos_eq(dst, src):
            return [dst[a].eq(src[a]) for a in range(dims)]

        def state_eq(dst, src):
            return [dst[f].eq(src[f]) for f in fields]

        # Search side: the held result.
        s_sample = Signal(narrow_pos)
        s_node = Signal(narrow_state)
        s_parent = Signal(self._index_bits)
        # Extend side: the sample being extended, its nearest node and parent index.
        sample = Signal(narrow_pos)
        node = Signal(narrow_state)
        parent = Signal(self._index_bits)
        rec = Signal(self.record_layout)
        # The node accepted last, until the search side has linked it into the tree. It is also
        # the record being emitted: nothing changes it, nor `parent`, before the record is taken.
        pend = Signal()
        pend_state = Signal(narrow_state)
        pend_index = Signal(self._index_bits)
        accepted = Signal(self._index_bits + 1)  # nodes of this run so far: the next index
        m.d.comb += [
            tree.q.sample.eq(smp.sample.payload),
            *state_eq(ext.node, node),
            *pos_eq(ext.sample, sample),
            self.nodes.payload.eq(rec),
            self.full.eq(accepted == self._capacity),
            *state_eq(tree.ins.state, pend_state),
            *state_eq(tree.c.state, pend_state),
            tree.c.index.eq(pend_index),
        ]
        for a, f in enumerate(kin.fields[:dims]):  # held from the request to its answer
            m.d.comb += [
                col.req.payload.p0[a].eq(getattr(node, f)),
                col.req.payload.p1[a].eq(getattr(ext.new, f)),
            ]
        col_sent = Signal()  # the edge's check request was taken
        core_id = self.core_id if self._identity == "port" else self._core_id
        m.d.comb += [rec.core.eq(core_id), rec.index.eq(pend_index), rec.parent.eq(parent)]
        m.d.comb += state_eq(rec.state, pend_state)

        running = Signal()  # between the root and done
        stale = Signal()  # the query started before `pend` was
        # accepted: its result must consider it
        queried = Signal()  # a query is in flight or its result held
        q_issue = Signal()  # a query starts this cycle
        s_hold = Signal()  # the search side holds an exact result
        take = Signal()  # the extend side takes the held result
        accept = Signal()  # the extend side accepts a node
        linked = Signal()  # `pend` is in the tree (this cycle)

        # -- search side: the tree's operations (link, query, consider) -----------------------
        # A query starts only when every accepted node is linked, so a held result lacks at
        # most the node accepted while it was in flight (`stale`): the consider adds it, which
        # makes it exactly the model's search over the grown tree, before the extend side may
        # take it -- during the query when the tree takes it then (`c_sent`), else after it.
        # The link of that node follows. When the result is already held as an extension ends, the
        # new node is *probed* while its edge is checked: considered as if accepted, the outcome
        # kept aside (`probe_wins`) and applied only if the edge is free.
        c_sent = Signal()
        probe_req = Signal()  # the extend side has a new node to check
        probe_go = Signal()  # ... and it is probed (pend_* take it)
        probed = Signal()  # the held result's probe is done
        probe_wins = Signal()
        best_state = Signal(narrow_state)  # the result's state: the candidate's if it won
        cand_won = tree.r.index == pend_index
        m.d.comb += [
            best_state[f].eq(Mux(cand_won, pend_state[f], tree.r.state[f])) for f in fields
        ]

        def query():
            m.d.comb += [smp.sample.ready.eq(1), tree.q.start.eq(1), q_issue.eq(1)]
            m.d.sync += pos_eq(s_sample, smp.sample.payload)
            m.next = "S_QUERY"

        with m.FSM(name="search"):
            with m.State("S_IDLE"):
                with m.If(running & pend & tree.ready):
                    m.d.comb += tree.ins.start.eq(1)
                    m.next = "S_LINK"
                with m.Elif(running & smp.sample.valid & tree.ready & ~pend):
                    query()
            with m.State("S_LINK"):  # the next query starts as the link ends
                with m.If(tree.q.ready):
                    m.d.comb += linked.eq(1)
                    with m.If(running & smp.sample.valid):
                        query()
                    with m.Else():
                        m.next = "S_IDLE"
            with m.State("S_QUERY"):
                m.d.comb += queried.eq(1)
                with m.If(tree.ready & ~tree.q.start):
                    m.d.sync += [s_node.eq(best_state), s_parent.eq(tree.r.index), c_sent.eq(0)]
                    with m.If(c_sent):
                        m.d.sync += stale.eq(0)
                    m.next = "S_HOLD"
                with m.Elif(stale & ~c_sent):
                    m.d.comb += tree.c.start.eq(1)
                    m.d.sync += c_sent.eq(tree.c.taken)
            with m.State("S_HOLD"):
                m.d.comb += [queried.eq(1), s_hold.eq(~stale)]
                with m.If(~running):
                    m.next = "S_IDLE"
                with m.Elif(stale & probed):  # the probed node was accepted
                    with m.If(probe_wins):
                        m.d.sync += [s_node.eq(pend_state), s_parent.eq(pend_index)]
                    m.d.sync += stale.eq(0)
                with m.Elif(stale):
                    m.d.comb += tree.c.start.eq(1)
                    m.next = "S_CONSIDER"
                with m.Elif(probe_req & ~pend & tree.ready):
                    m.d.comb += probe_go.eq(1)
                    m.next = "S_PROBE_ISSUE"
                with m.Elif(take):  # go on at once: link, or the next query
                    m.d.sync += probed.eq(0)
                    with m.If(pend & tree.ready):
                        m.d.comb += tree.ins.start.eq(1)
                        m.next = "S_LINK"
                    with m.Elif(~pend & smp.sample.valid & tree.ready):
                        query()
                    with m.Else():
                        m.next = "S_IDLE"
                with m.Elif(pend):
                    m.d.comb += tree.ins.start.eq(1)
                    m.next = "S_HOLD_LINK"
            with m.State("S_PROBE_ISSUE"):  # pend_* hold the candidate now
                m.d.comb += [queried.eq(1), tree.c.start.eq(1)]
                m.next = "S_PROBE"
            with m.State("S_PROBE"):
                m.d.comb += queried.eq(1)
                with m.If(tree.ready & ~tree.c.start):
                    m.d.sync += [probed.eq(1), probe_wins.eq(tree.r.index == pend_index)]
                    m.next = "S_HOLD"
            with m.State("S_CONSIDER"):
                m.d.comb += queried.eq(1)
                with m.If(tree.ready & ~tree.c.start):
                    m.d.sync += [s_node.eq(best_state), s_parent.eq(tree.r.index), stale.eq(0)]
                    m.next = "S_HOLD"
            with m.State("S_HOLD_LINK"):  # link while the result is held
                m.d.comb += [queried.eq(1), s_hold.eq(1)]
                with m.If(tree.q.ready):
                    m.d.comb += linked.eq(1)
                    with m.If(take | ~running):
                        m.next = "S_IDLE"
                    with m.Else():
                        m.next = "S_HOLD"
                with m.Elif(take | ~running):
                    m.next = "S_LINK"
                with m.If(take):
                    m.d.sync += probed.eq(0)
        with m.If(accept):
            m.d.sync += [pend.eq(1), stale.eq(queried | q_issue)]
        with m.Elif(linked):
            m.d.sync += pend.eq(0)

        # -- extend side and run control ---------------------------------------------------------
        new_rec = [
            *state_eq(pend_state, ext.new),
            pend_index.eq(accepted),
            accepted.eq(accepted + 1),
        ]
        with m.FSM(name="extend"):
            with m.State("IDLE"):
                with m.If(self.start):
                    m.d.sync += [
                        self.done.eq(0),
                        self.samples.eq(0),
                        self.rejections.eq(0),
                        accepted.eq(0),
                        pend.eq(0),
                        stale.eq(0),
                        c_sent.eq(0),
                        probed.eq(0),
                    ]
                    m.d.comb += [smp.load.eq(1), ext.init.eq(1)]
                    m.next = "PREP"
            with m.State("PREP"):  # empty the tree of the previous run
                m.d.comb += self.busy.eq(1)
                with m.If(tree.ready):
                    with m.If(tree.count != 0):
                        m.d.comb += tree.clear.eq(1)
                    m.next = "INIT"
            with m.State("INIT"):  # the root: emitted now, linked first
                m.d.comb += self.busy.eq(1)
                with m.If(tree.ready & ~tree.clear & ext.ready):
                    m.d.comb += accept.eq(1)
                    m.d.sync += [
                        parent.eq(0),
                        *state_eq(pend_state, cfg.start),
                        pend_index.eq(0),
                        accepted.eq(1),
                        running.eq(1),
                    ]
                    m.next = "EMIT"
            with m.State("WAIT"):
                m.d.comb += self.busy.eq(1)
                with m.If(self.stop):
                    m.d.sync += [self.done.eq(1), running.eq(0)]
                    m.next = "IDLE"
                with m.Elif(s_hold):
                    m.d.comb += take.eq(1)
                    m.d.sync += [
                        sample.eq(s_sample),
                        node.eq(s_node),
                        parent.eq(s_parent),
                        self.samples.eq(self.samples + 1),
                    ]
                    m.next = "EXTEND_START"
            with m.State("EXTEND_START"):  # the operands are registered now
                m.d.comb += [self.busy.eq(1), ext.op.start.eq(1)]
                m.next = "EXTEND"
            with m.State("EXTEND"):
                m.d.comb += self.busy.eq(1)
                with m.If(Handshake.finished(ext.op)):
                    m.d.comb += [col.req.valid.eq(1), probe_req.eq(1)]
                    m.d.sync += col_sent.eq(col.req.ready)
                    with m.If(probe_go):
                        m.d.sync += [*state_eq(pend_state, ext.new), pend_index.eq(accepted)]
                    m.next = "COLLIDE"
            with m.State("COLLIDE"):
                m.d.comb += self.busy.eq(1)
                with m.If(~col_sent):  # a shared checker busy with another core's edge
                    m.d.comb += col.req.valid.eq(1)
                    m.d.sync += col_sent.eq(col.req.ready)
                with m.If(col.resp.valid):
                    with m.If(~col.resp.free):
                        m.d.sync += self.rejections.eq(self.rejections + 1)
                        m.next = "WAIT"
                    with m.Elif(~pend):
                        m.d.comb += accept.eq(1)
                        m.d.sync += new_rec
                        m.next = "EMIT"
                    with m.Else():
                        m.next = "ACCEPT"
            with m.State("ACCEPT"):  # the previous node is still being linked
                m.d.comb += self.busy.eq(1)
                with m.If(~pend):
                    m.d.comb += accept.eq(1)
                    m.d.sync += new_rec
                    m.next = "EMIT"
            with m.State("EMIT"):
                m.d.comb += [self.busy.eq(1), self.nodes.valid.eq(1)]
                with m.If(self.nodes.ready):
                    with m.If(self.full):
                        m.d.sync += [self.done.eq(1), running.eq(0)]
                        m.next = "IDLE"
                    with m.Else():
                        m.next = "WAIT"
        return m

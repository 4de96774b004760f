"""Whole systems: N RRT cores, a write network, the global roadmap, counters.

:class:`WriteNetwork` is the network alone (any split of its inputs into combinatorial and
hierarchical ones): hierarchical inputs go through the POLL/FIFO tree, whose root is one more
port of the combinatorial roadmap writer beside the combinatorial inputs. So:

* ``hierarchical``: every input in the tree, the root the roadmap's only port;
* ``combinatorial``: every input a roadmap port (N ports, all written in the same cycle);
* ``hybrid``: M inputs combinatorial, N - M in the tree, M + 1 ports (M = 0 and M = N are the
  other two).

:class:`RrtSystem` adds the cores (configured from an exploration plan; two cores share each map
block RAM, one port each; ``cordic_share`` consecutive cores share one
:class:`~.cordic_pipe.PipelinedCordic`, a lone core keeps an iterative CORDIC of its own) and
the run control: ``start`` clears the roadmap and starts every
core; a cycle counter runs until the roadmap holds ``target`` records, then the cores are
stopped and ``done`` rises as soon as the roadmap's read view has settled (a sweep of its bank
walker, M + 1 cycles; ``busy`` stays high until then), the paper's interrupt-driven counter. If
every core is full and nothing has been written for 64 cycles before the target is reached,
``done`` rises with ``incomplete``. A run ends with work still in the units: records the
roadmap had no room for wait in the cores' outputs and the tree's FIFOs, and some cores are
still extending. So a ``start`` after a run first *flushes*: for one cycle it resets the cores,
the CORDICs, the collision checkers and the write network (not the map memories, not the
roadmap's records until the new run clears them), then waits :func:`settle_cycles` + 1 cycles
(``busy`` and not ``done`` meanwhile) and starts the run as after a reset: the same records
and the same ``cycles`` as the first run of the same seeds. Each combinatorial core's bank
holds its tree capacity, the tree's bank the sum of its cores' (each at most the roadmap
depth): no bank can overflow.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, cast

from amaranth.hdl import ShapeLike

from amaranth import Const, Module, ResetInserter, Signal
from amaranth.lib import stream, wiring
from amaranth.lib.wiring import In, Out

from ..checks import check_int
from ..model.explore import ExplorationPlan
from ..planning import DEFAULT_POWER_BUDGET, combinatorial_cores, resolve_m
from ..planning.models import ARCHS
from .cordic import DEFAULT_UNROLL
from .collision_port import DEFAULT_COLLISION_SHARE, MAX_COLLISION_SHARE, CollisionServer
from .cordic_pipe import PipelinedCordic, cordic_clusters, default_cordic_share
from .bundle import bundle_instance
from .core import RrtCore, config_layout, config_value
from .hierarchy import DEFAULT_RADIX, HierarchicalNetwork
from .mapmem import MapMemory, map_load_signature
from .records import bits_for, coord_bits_for, record_layout
from .round_robin import clusters
from .roadmap import Roadmap

if TYPE_CHECKING:
    from ..model.kinematics import Kinematics

__all__ = ["WriteNetwork", "RrtSystem", "split_cores", "settle_cycles", "ARCHS"]

_IDLE_LIMIT = 64


def settle_cycles(plan: ExplorationPlan) -> int:
    """Cycles from the end of reset until every core of a system of ``plan`` can start at
    once: a box tree writes its head table empty after reset, one entry a cycle
    (:class:`~.boxtree.BoxTreeUnit`'s CLEAR), so the largest box grid's entries, plus 16. A
    start before then waits in the core (its cycle count then includes the rest of the
    clearing); the testbenches settle this long so that T counts the run alone."""
    return max(c.boxes.count for c in plan.configs) + 16


def split_cores(
    arch: str, n: int, m: int | str | None = None, comb_cores: Iterable[int] | None = None
) -> tuple[int, ...]:
    """The sorted tuple of combinatorial input indices for ``arch`` (a network has no map, so
    a hybrid with 0 < M < N must be told which: :class:`RrtSystem` asks
    :func:`hybrid_rrt.planning.combinatorial_cores`)."""
    if arch not in ARCHS:
        raise ValueError(f"Architecture must be one of {', '.join(ARCHS)}, not {arch!r}")
    if arch == "hierarchical":
        if m not in (None, 0):
            raise ValueError(f"A hierarchical system has M = 0, not {m!r}")
        return ()
    if arch == "combinatorial":
        if m not in (None, n):
            raise ValueError(f"A combinatorial system has M = N = {n}, not {m!r}")
        return tuple(range(n))
    if comb_cores is not None:
        comb = tuple(sorted({int(c) for c in comb_cores}))
        if any(not 0 <= c < n for c in comb):
            raise ValueError(f"Combinatorial cores must be indices below {n}, not {comb_cores!r}")
        if m is not None and len(comb) != m:
            raise ValueError(f"{len(comb)} combinatorial cores given for M = {m}")
        return comb
    if m is None:
        raise ValueError("A hybrid system needs M (or the list of combinatorial cores)")
    m = check_int(m, "M", lo=0, hi=n)
    if m not in (0, n):
        raise ValueError(
            f"A hybrid with M = {m} of N = {n} needs its combinatorial cores "
            f"(comb_cores; hybrid_rrt.planning.combinatorial_cores picks them)"
        )
    return tuple(range(m))


class WriteNetwork(wiring.Component):
    """``n`` record streams into the roadmap, ``comb`` of them combinatorially.

    ``input_depths`` (one per input, default ``depth`` each) are the records each input can
    deliver (a core's tree capacity): a combinatorial input's bank holds that many, the tree's
    bank their sum (each at most ``depth``). ``fifo_depth`` and ``radix`` shape the tree
    (:class:`~.hierarchy.HierarchicalNetwork`).

    Members
    -------
    i : In(stream.Signature(shape)).array(n)
    target, clear, count, full, r_addr, r_data, settled : as :class:`~.roadmap.Roadmap`.
    writes : Out
        Records granted in the previous cycle.
    """

    def __init__(
        self,
        shape: ShapeLike,
        n: int,
        *,
        comb: Iterable[int] = (),
        depth: int,
        fifo_depth: int = 16,
        count_bits: int = 16,
        input_depths: Sequence[int] | None = None,
        radix: int = DEFAULT_RADIX,
    ) -> None:
        n = check_int(n, "Number of inputs", lo=1)
        depth = check_int(depth, "Depth", lo=1)
        fifo_depth = check_int(fifo_depth, "FIFO depth", lo=1)
        comb = tuple(sorted(check_int(c, "Combinatorial input") for c in comb))
        if any(not 0 <= c < n for c in comb) or len(set(comb)) != len(comb):
            raise ValueError(
                f"Combinatorial inputs must be distinct indices below {n}, not {comb!r}"
            )
        self._shape = shape
        self._n = n
        self._comb = comb
        self._hier = tuple(k for k in range(n) if k not in comb)
        self._ports = len(comb) + (1 if self._hier else 0)
        self._fifo_depth = fifo_depth
        if input_depths is None:
            input_depths = (depth,) * n
        input_depths = tuple(check_int(d, "Input depth", lo=1) for d in input_depths)
        if len(input_depths) != n:
            raise ValueError(f"{len(input_depths)} input depths given for {n} inputs")
        port_depths = [input_depths[k] for k in comb]
        if self._hier:
            port_depths.append(sum(input_depths[k] for k in self._hier))
        self._roadmap = Roadmap(
            shape,
            ports=self._ports,
            depth=depth,
            count_bits=count_bits,
            port_depths=[min(d, depth) for d in port_depths],
        )
        self._tree = (
            HierarchicalNetwork(shape, len(self._hier), fifo_depth=fifo_depth, radix=radix)
            if self._hier
            else None
        )
        rm = self._roadmap
        super().__init__(
            {
                "i": In(stream.Signature(shape)).array(n),
                "target": In(count_bits),
                "clear": In(1),
                "count": Out(count_bits),
                "full": Out(1),
                "r_addr": In(len(rm.r_addr)),
                "r_data": Out(shape),
                "settled": Out(1),
                "writes": Out(range(self._ports + 1)),
            }
        )

    @property
    def ports(self):
        return self._ports

    @property
    def comb(self):
        return self._comb

    @property
    def hier(self):
        return self._hier

    _ROADMAP = "roadmap"  # the roadmap writer's submodule name

    @property
    def roadmap(self):
        return self._roadmap

    def rows(self):
        """The roadmap's memory rows (:meth:`.roadmap.Roadmap.rows`), named from here."""
        return tuple(r.below(self._ROADMAP) for r in self._roadmap.rows())

    @property
    def tree(self):
        """The :class:`~.hierarchy.HierarchicalNetwork` of the hierarchical inputs (None if
        every input is combinatorial)."""
        return self._tree

    def elaborate(self, platform):
        m = Module()
        m.submodules[self._ROADMAP] = rm = self._roadmap
        port = 0
        for k in self._comb:
            wiring.connect(m, wiring.flipped(self.i[k]), rm.i[port])
            port += 1
        if self._tree is not None:
            m.submodules.tree = tree = self._tree
            for j, k in enumerate(self._hier):
                wiring.connect(m, wiring.flipped(self.i[k]), tree.i[j])
            wiring.connect(m, tree.o, rm.i[port])
        m.d.comb += [
            rm.target.eq(self.target),
            rm.clear.eq(self.clear),
            self.count.eq(rm.count),
            self.full.eq(rm.full),
            rm.r_addr.eq(self.r_addr),
            self.r_data.eq(rm.r_data),
            self.settled.eq(rm.settled),
            self.writes.eq(rm.arbiter.writes),
        ]
        return m


class RrtSystem(wiring.Component):
    """N cores of an exploration plan with a write network.

    Parameters
    ----------
    plan : ExplorationPlan
    arch : str
        "hierarchical", "combinatorial" or "hybrid".
    m : int or "auto"
        Hybrid: the number of combinatorial cores, or "auto" for the planner's M under
        ``power_budget`` (:func:`hybrid_rrt.planning.resolve_m`, as ``hybrid-rrt --m auto``).
    comb_cores : sequence of int
        Hybrid: which cores are combinatorial. Default: the M cores with the largest BFS area,
        :func:`hybrid_rrt.planning.combinatorial_cores` (what the command line builds).
    power_budget : float or "mid"
        Watts, for ``m="auto"`` (default: :data:`hybrid_rrt.planning.DEFAULT_POWER_BUDGET`).
    depth : int
        Roadmap capacity (default: the plan's target, at least the largest ``target``).
    fifo_depth, unroll : int
    radix : int
        Children per POLL of the hierarchical tree (:class:`~.hierarchy.HierarchicalNetwork`;
        default 4, 2 for the paper's binary tree).
    cordic_share : int or None
        Cores per shared pipelined CORDIC (:func:`~.cordic_pipe.cordic_clusters`); 1: every
        core its own iterative CORDIC (``unroll`` applies to those). None:
        :func:`~.cordic_pipe.default_cordic_share` of the robot (16 for differential drive, 8
        for the 3-D robots).
    collision_share : int
        Cores per shared collision checker (:class:`~.collision_port.CollisionServer`, 1 to
        8; default :data:`~.collision_port.DEFAULT_COLLISION_SHARE`); 1: every core its own.
        Two block-RAM map ports serve two checkers (with 1, two cores).
    search : str or None
        The cores' nearest search (:class:`~hybrid_rrt.gateware.core.RrtCore`'s ``search``:
        "box" or "scan"; None: :func:`~.scantree.default_search` of the capacity).
    runtime_config : str
        "seeds" (default): each core's configuration is built in from the plan except its LFSR
        seed (``seeds``). "all": every field of every core comes from ``config`` (for a host
        that writes them, such as the Zedboard's AXI4-Lite registers). The box grids stay
        elaboration parameters from the plan: the search is exact for any region, and fastest
        for the plan's.
    map_load : bool
        Add a ``map_load`` port that writes one map cell per cycle into every map block RAM
        (through port 0, shared with the first checker of each pair: no extra block RAM; see
        :class:`~.mapmem.MapMemory`). Load only while not busy. The plan's grid is the initial
        content and fixes the grid size.
    units_module : str or None
        Elaborate :attr:`units` (the cores and the CORDICs, collision checkers and map
        memories they share) as one ``Instance`` of this Verilog module
        (:func:`~.bundle.bundle_instance`): the Verilog of ``ComponentBundle(system.units)``
        (:class:`~.bundle.ComponentBundle`), converted on its own as ``units_module``, must
        come with the system's. The units are the same for every architecture of a plan, so a
        simulator's build converts them once for all three
        (:func:`hybrid_rrt.sim.hdl.system_build`). The cores then take their number and box
        origin as inputs (``identity="port"`` of :class:`~hybrid_rrt.gateware.core.RrtCore`),
        which the system drives with the constants: cores that differ only in them are one
        design, which the build converts and compiles once. None (default): they are
        submodules with those constants built in.

    Members
    -------
    start : In(1), target : In(16)
    seeds : In(32).array(n)
        Each core's LFSR seed (the rest of the configuration is built in from the plan), so
        repetitions with other seeds reuse the same design. (``runtime_config="seeds"``)
    config : In(config_layout).array(n)
        Every core's configuration. (``runtime_config="all"``)
    busy, done, incomplete : Out(1)
    cycles : Out(32), count : Out(16)
    r_addr : In, r_data : Out(record)
    map_load : In(map_load_signature) (``map_load=True``)
        ``addr`` (a cell's storage address), ``data``, ``en``: written to every map copy.
    """

    def __init__(
        self,
        plan: ExplorationPlan,
        *,
        arch: str,
        m: int | str | None = None,
        comb_cores: Iterable[int] | None = None,
        depth: int | None = None,
        fifo_depth: int = 16,
        unroll: int = DEFAULT_UNROLL,
        runtime_config: str = "seeds",
        power_budget: float | str = DEFAULT_POWER_BUDGET,
        map_load: bool = False,
        cordic_share: int | None = None,
        radix: int = DEFAULT_RADIX,
        collision_share: int = DEFAULT_COLLISION_SHARE,
        search: str | None = None,
        units_module: str | None = None,
    ) -> None:
        if units_module is not None and not isinstance(units_module, str):
            raise TypeError(f"Units module must be a module name or None, not {units_module!r}")
        if units_module == "":
            raise ValueError("Units module must be a non-empty module name")
        self._units_module = units_module
        collision_share = check_int(
            collision_share, "Collision share", lo=1, hi=MAX_COLLISION_SHARE
        )
        if not isinstance(map_load, bool):
            raise TypeError(f"Map load must be a bool, not {map_load!r}")
        self._map_load = map_load
        if runtime_config not in ("seeds", "all"):
            raise ValueError(f"Runtime config must be seeds or all, not {runtime_config!r}")
        self._runtime = runtime_config
        if not isinstance(plan, ExplorationPlan):
            raise TypeError(f"Plan must be an ExplorationPlan, not {plan!r}")
        if depth is not None:
            depth = check_int(depth, "Depth", lo=1)
        fifo_depth = check_int(fifo_depth, "FIFO depth", lo=1)
        n = plan.n
        self._plan = plan
        self._arch = arch
        if arch == "hybrid" and m is not None:
            m = resolve_m(n, m, power_budget)
            if comb_cores is None:
                comb_cores = combinatorial_cores(plan, m)
        self._comb = split_cores(arch, n, m, comb_cores)
        kin = cast("Kinematics", plan.kinematics)  # ExplorationPlan types it as object
        cap = max(c.capacity for c in plan.configs)
        self._core_bits = bits_for(n)
        self._index_bits = bits_for(cap)
        self._coord_bits = coord_bits_for(plan.grid)
        self._record = record_layout(
            kin, index_bits=self._index_bits, core_bits=self._core_bits, coord_bits=self._coord_bits
        )
        if cordic_share is None:
            cordic_share = default_cordic_share(kin)
        self._cordic_share = cordic_share
        self._clusters = cordic_clusters(n, cordic_share)
        shared = {k for group in self._clusters if len(group) > 1 for k in group}
        self._col_groups = clusters(n, collision_share, "Collision share")
        self._col_servers = (
            [CollisionServer(plan.grid.shape, ports=len(g)) for g in self._col_groups]
            if collision_share > 1
            else []
        )
        self._cores = [
            RrtCore(
                kin,
                c.grid,
                capacity=cap,
                boxes=c.boxes,
                core_id=c.core_id,
                core_bits=self._core_bits,
                unroll=unroll,
                map_port="external",
                cordic="external" if k in shared else "internal",
                # built-in configuration: the step is a constant (no prescale multiplier)
                step=config_value(c)["step"] if runtime_config == "seeds" else None,
                collision="external" if self._col_servers else "internal",
                search=search,
                identity="built-in" if units_module is None else "port",
            )
            for k, c in enumerate(plan.configs)
        ]
        self._pipes = [
            PipelinedCordic(kin.cordic, input_bits=self._coord_bits + 1, ports=len(group))
            if len(group) > 1
            else None
            for group in self._clusters
        ]
        users = self.map_users
        self._maps = [
            MapMemory(plan.grid, ports=len(users[pair : pair + 2]), writable=map_load)
            for pair in range(0, len(users), 2)
        ]
        caps = [min(c.capacity, 65535) for c in plan.configs]
        self._depth = depth or min(sum(caps), 65535)
        self._network = WriteNetwork(
            self._record,
            n,
            comb=self._comb,
            depth=self._depth,
            fifo_depth=fifo_depth,
            input_depths=caps,
            radix=radix,
        )
        cfg_member = (
            {"seeds": In(32).array(n)}
            if runtime_config == "seeds"
            else {"config": In(config_layout(kin)).array(n)}
        )
        load_member = (
            {"map_load": In(map_load_signature(max(1, (plan.grid.storage_bits - 1).bit_length())))}
            if map_load
            else {}
        )
        super().__init__(
            {
                "start": In(1),
                "target": In(16),
                **cfg_member,
                **load_member,
                "busy": Out(1),
                "done": Out(1),
                "incomplete": Out(1),
                "cycles": Out(32),
                "count": Out(16),
                "r_addr": In(len(self._network.r_addr)),
                "r_data": Out(self._record),
            }
        )

    @property
    def search(self):
        """The cores' nearest search, "box" or "scan"
        (:class:`~hybrid_rrt.gateware.core.RrtCore`'s ``search``)."""
        return self._cores[0].search

    @property
    def record_layout(self):
        return self._record

    @property
    def plan(self):
        return self._plan

    @property
    def cores(self):
        return tuple(self._cores)

    @property
    def units(self):
        """What every architecture of the plan has, by submodule name: the cores
        (``core<k>``), their pipelined CORDICs (``cordic<c>``), collision checkers
        (``collision<first core>``) and map memories (``map<p>``); the architecture adds its
        write network and the run control. In the ``units_module``
        (:class:`~.bundle.ComponentBundle`) a unit's ports are ``<name>__<port>``."""
        units = {f"core{k}": core for k, core in enumerate(self._cores)}
        units |= {f"cordic{c}": p for c, p in enumerate(self._pipes) if p is not None}
        units |= {f"collision{g[0]}": s for g, s in zip(self._col_groups, self._col_servers)}
        units |= {f"map{p}": mem for p, mem in enumerate(self._maps)}
        return units

    @property
    def index_bits(self):
        return self._index_bits

    @property
    def core_bits(self):
        return self._core_bits

    @property
    def coord_bits(self):
        return self._coord_bits

    @property
    def record_widths(self):
        """``{index_bits, core_bits, coord_bits}``: the record's design widths (the keyword
        arguments of :func:`~.records.record_layout` and :func:`~.records.record_from_int`)."""
        return {
            "index_bits": self._index_bits,
            "core_bits": self._core_bits,
            "coord_bits": self._coord_bits,
        }

    @property
    def comb_cores(self):
        return self._comb

    @property
    def cordic_share(self):
        """Cores per shared CORDIC (the ``cordic_share`` given, or its default)."""
        return self._cordic_share

    @property
    def cordic_clusters(self):
        """The cores sharing each CORDIC (:func:`~.cordic_pipe.cordic_clusters`)."""
        return self._clusters

    @property
    def collision_servers(self):
        """The shared collision checkers, one per group of :attr:`collision_groups` (none
        when every core has its own)."""
        return tuple(self._col_servers)

    @property
    def collision_groups(self):
        """The cores sharing each collision checker."""
        return self._col_groups

    @property
    def map_users(self):
        """What reads the map memories, two per memory: the shared collision checkers, or the
        cores when each has its own."""
        return self.collision_servers or self.cores

    @property
    def cordic_pipes(self):
        """Each cluster's :class:`~.cordic_pipe.PipelinedCordic` (None for a lone core)."""
        return tuple(self._pipes)

    _NETWORK = "network"  # the write network's submodule name

    @property
    def network(self):
        return self._network

    @property
    def depth(self):
        return self._network.roadmap.memory.depth

    def roadmap_rows(self):
        """Where the roadmap's records are in this system's Verilog (:class:`~.roadmap.
        MemoryRow`, hierarchical names below the top), in the order of ``r_addr``'s address
        space: what a simulation reads instead of clocking the read port
        (:func:`hybrid_rrt.sim.hdl.system_build`'s fast-path read-out)."""
        return tuple(r.below(self._NETWORK) for r in self._network.rows())

    def elaborate(self, platform):
        m = Module()
        plan = self._plan
        net = self._network
        flush = Signal()  # a start after a run: the units and the network back to reset
        m.submodules[self._NETWORK] = ResetInserter(flush)(net)
        cores = self._cores
        if self._units_module is not None:
            m.submodules.units = bundle_instance(self._units_module, self.units, reset=flush)
            for core in cores:
                for name, value in core.identity_values().items():
                    m.d.comb += getattr(core, name).eq(value)
        else:
            for name, unit in self.units.items():
                is_map = any(unit is mem for mem in self._maps)  # cells, no run state
                m.submodules[name] = unit if is_map else ResetInserter(flush)(unit)
        for k, core in enumerate(cores):
            if self._runtime == "all":
                m.d.comb += core.config.eq(self.config[k])
            else:
                m.d.comb += core.config.eq(
                    config_layout(plan.kinematics).const(config_value(plan.configs[k]))
                )
                m.d.comb += core.config.seed.eq(self.seeds[k])
            wiring.connect(m, core.nodes, net.i[k])
        for group, pipe in zip(self._clusters, self._pipes):
            if pipe is not None:
                for j, k in enumerate(group):
                    wiring.connect(m, cores[k].cordic, pipe.port[j])
        for group, server in zip(self._col_groups, self._col_servers):
            for j, k in enumerate(group):
                wiring.connect(m, cores[k].collision, server.port[j])
        users = self.map_users
        for pair, mem in zip(range(0, len(users), 2), self._maps):
            group = users[pair : pair + 2]
            if self._map_load:
                m.d.comb += [
                    mem.load.addr.eq(self.map_load.addr),
                    mem.load.data.eq(self.map_load.data),
                    mem.load.en.eq(self.map_load.en),
                ]
            for j, user in enumerate(group):
                wiring.connect(m, user.map, getattr(mem, f"port{j}"))

        running = Signal()
        finishing = Signal()  # the cores are stopped; done waits for the roadmap's view
        ran = Signal()  # a run has started since the last reset or flush
        # a flushed start begins settle_cycles + 1 edges after the reset's, as the testbenches
        # start a run after a reset: with settle_cycles alone the hierarchical and hybrid N = 4
        # runs took one cycle more than their first (state that moves while idle; not traced)
        settle = settle_cycles(plan) + 1
        restart = Signal(range(settle + 1))  # cycles left until a flushed start begins
        go = Signal()  # a run begins
        busy = Signal()
        stopped = Signal()
        idle_cycles = Signal(range(_IDLE_LIMIT + 1))
        all_done = Signal()
        m.d.comb += all_done.eq(Const(1) if not cores else _all([c.done for c in cores]))
        m.d.comb += [
            net.target.eq(self.target),
            net.r_addr.eq(self.r_addr),
            self.r_data.eq(net.r_data),
            self.count.eq(net.count),
            busy.eq(running | finishing | (restart != 0)),
            self.busy.eq(busy),
            flush.eq(self.start & ~busy & ran),
            go.eq((self.start & ~busy & ~ran) | (restart == 1)),
        ]
        for core in cores:
            m.d.comb += [core.start.eq(go), core.stop.eq(stopped)]
        with m.If(flush):
            m.d.sync += [
                ran.eq(0),
                restart.eq(settle),
                self.done.eq(0),
                self.incomplete.eq(0),
            ]
        with m.Elif(go):
            m.d.comb += net.clear.eq(1)
            m.d.sync += [
                ran.eq(1),
                restart.eq(0),
                running.eq(1),
                stopped.eq(0),
                self.done.eq(0),
                self.incomplete.eq(0),
                self.cycles.eq(0),
                idle_cycles.eq(0),
            ]
        with m.Elif(restart != 0):
            m.d.sync += restart.eq(restart - 1)
        with m.Elif(finishing):
            with m.If(net.settled):
                m.d.sync += [finishing.eq(0), self.done.eq(1)]
        with m.Elif(running):
            m.d.sync += self.cycles.eq(self.cycles + 1)
            with m.If(net.full):
                m.d.sync += [running.eq(0), stopped.eq(1), finishing.eq(1)]
            with m.Elif(all_done & (net.writes == 0)):
                with m.If(idle_cycles == _IDLE_LIMIT):
                    m.d.sync += [
                        running.eq(0),
                        stopped.eq(1),
                        finishing.eq(1),
                        self.incomplete.eq(1),
                    ]
                with m.Else():
                    m.d.sync += idle_cycles.eq(idle_cycles + 1)
            with m.Else():
                m.d.sync += idle_cycles.eq(0)
        return m


def _all(signals):
    out = signals[0]
    for s in signals[1:]:
        out = out & s
    return out

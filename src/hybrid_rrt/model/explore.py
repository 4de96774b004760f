"""Exploration by N cores and the check of a roadmap produced by hardware.

Each core grows its own tree from its own start inside its own region (the paper's exploratory
decomposition, :mod:`hybrid_rrt.maps.starts`). The model gives each core's node sequence; which
nodes reach the global roadmap first depends on the write network's timing, which only the
gateware (or its simulation) knows. :func:`check_roadmap` therefore validates a roadmap against
the per-core sequences: every record must equal the model's record for its (core, local index),
each core's records must appear in index order 0, 1, 2, ... (so they form a prefix of its
sequence: nothing missing in between, nothing duplicated).

:func:`explore` runs the model alone, for the ``explore`` command and for planning: it interleaves
the cores by an estimated cycle count (:func:`estimate_cycles`) until the roadmap holds ``nodes``.
"""

import heapq
import math
from dataclasses import dataclass, field

from ..checks import check_int
from ..maps.grid import OccupancyGrid, pow2_ceil
from ..maps.starts import decompose
from .core import MAX_CAPACITY, CoreConfig, RrtCore
from .sampler import Region

__all__ = [
    "ExplorationPlan",
    "plan_exploration",
    "derive_seed",
    "explore",
    "Exploration",
    "check_roadmap",
    "RoadmapCheck",
    "estimate_cycles",
    "default_capacity",
    "tree_share",
]

_M64 = (1 << 64) - 1


def derive_seed(seed, core):
    """The LFSR seed of ``core`` from a run's ``seed``: SplitMix64 of ``seed * 2**16 + core``,
    folded to 32 bits; a zero result (which would lock the LFSR) becomes 1."""
    z = ((seed << 16) + core + 0x9E3779B97F4A7C15) & _M64
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _M64
    z ^= z >> 31
    out = (z ^ (z >> 32)) & 0xFFFFFFFF
    return out or 1


def tree_share(nodes, n):
    """Each core's share of a roadmap of ``nodes`` nodes over ``n`` cores: ``ceil(nodes / n)``,
    the tree size at which a core of an ``n``-core system is measured and checked."""
    return -(-nodes // n)


def default_capacity(nodes, n):
    """Tree capacity per core for ``nodes`` roadmap nodes over ``n`` cores: the power of two at
    or above 1.5 * nodes / n (cores grow at different rates), at least 16."""
    want = max(16, math.ceil(1.5 * nodes / n))
    return min(MAX_CAPACITY, pow2_ceil(want))


@dataclass(frozen=True)
class ExplorationPlan:
    """The configuration of N cores on one map."""

    grid: OccupancyGrid
    kinematics: object
    configs: tuple
    seed: int
    starts: str

    @property
    def n(self):
        return len(self.configs)


def plan_exploration(
    grid,
    kinematics,
    n,
    *,
    seed=1,
    starts="kmeans",
    regions="voronoi",
    capacity=None,
    nodes=10000,
    goal=None,
    goal_bias=0,
    starts_seed=None,
):
    """Configs of ``n`` cores: LFSR seeds from :func:`derive_seed` of ``seed``, starts and
    regions from :func:`hybrid_rrt.maps.starts.decompose` seeded with ``starts_seed`` (default:
    ``seed``), capacity from :func:`default_capacity`. Repetitions that keep ``starts_seed``
    and vary ``seed`` change only the cores' random streams, which the gateware takes as inputs,
    so one build serves them all."""
    if grid.ndim != kinematics.dims:
        from ..maps.grid import MapError

        raise MapError(
            f"{kinematics.name} kinematics needs a {kinematics.dims}-D map; "
            f"{grid.name!r} is {grid.ndim}-D"
        )
    grid.check_on_chip()
    seed = check_int(seed, "Seed", lo=0)
    dec = decompose(
        grid, n, seed=seed if starts_seed is None else starts_seed, starts=starts, regions=regions
    )
    cap = default_capacity(nodes, n) if capacity is None else capacity
    configs = []
    for i, (cell, (lo, hi)) in enumerate(zip(dec.starts, dec.regions)):
        pos = tuple((c << 8) + 128 for c in cell)
        region = Region.cells(lo, hi)
        heading = start_heading(grid, kinematics, pos, region)
        configs.append(
            CoreConfig(
                kinematics=kinematics,
                grid=grid,
                seed=derive_seed(seed, i),
                start=kinematics.initial_state(pos, heading),
                region=region,
                capacity=cap,
                goal=goal,
                goal_bias=goal_bias,
                core_id=i,
            )
        )
    return ExplorationPlan(grid, kinematics, tuple(configs), seed, dec.method)


def start_heading(grid, kinematics, pos, region):
    """The root's heading (raw Q3.13) for robots with one: of the 16 directions k * pi / 8, the
    one closest to the direction of the region's centre whose first full step is collision-free
    (a root facing a wall could never grow under a bounded turn). 0 if none is free."""
    if kinematics.dims == 3 and not kinematics.angle_fields:
        return 0
    from ..fixed import PI, wrap_angle
    from .collision import check_edge

    c = kinematics.cordic
    centre = [(lo + hi) // 2 for lo, hi in zip(region.lo, region.hi)]
    toward, _ = c.vector(centre[0] - pos[0], centre[1] - pos[1])
    candidates = sorted((wrap_angle(k * PI // 8), k) for k in range(-7, 9))
    candidates.sort(key=lambda hk: (abs(wrap_angle(hk[0] - toward)), hk[1]))
    for heading, _ in candidates:
        dx, dy = c.rotate(kinematics.step, heading)
        end = (pos[0] + dx, pos[1] + dy) + tuple(pos[2:])
        if check_edge(grid.blocked, grid.shape, tuple(pos), end)[0]:
            return heading
    return 0


def estimate_cycles(cost, map_reads, kinematics):
    """A cycle estimate for one sample of a sequential core, used only to interleave cores in
    :func:`explore` (the gateware's real cycles are measured in simulation): one cycle per box
    considered and per read, three per ring for the stop test, ``iterations + 2`` per CORDIC
    operation, and four for sampling and the write."""
    it = kinematics.cordic.iterations + 2
    return (
        cost.considered
        + cost.box_reads
        + cost.node_reads
        + 3 * cost.rings
        + kinematics.cordic_ops * it
        + map_reads
        + 4
    )


@dataclass
class Exploration:
    """What :func:`explore` produced."""

    plan: ExplorationPlan
    cores: list
    roadmap: list = field(default_factory=list)  # NodeRecords in roadmap order

    @property
    def nodes_per_core(self):
        counts = [0] * self.plan.n
        for rec in self.roadmap:
            counts[rec.core] += 1
        return counts


def explore(plan, nodes):
    """Grow all cores, interleaved by estimated time, until the roadmap holds ``nodes`` records
    (roots included) or every core is full."""
    nodes = check_int(nodes, "Nodes", lo=1)
    cores = [RrtCore(c) for c in plan.configs]
    result = Exploration(plan, cores)
    for core in cores:  # every root is written first
        if len(result.roadmap) < nodes:
            result.roadmap.append(core.records[0])
    clocks = [(0, i) for i in range(len(cores))]
    heapq.heapify(clocks)
    kin = plan.kinematics
    while len(result.roadmap) < nodes and clocks:
        t, i = heapq.heappop(clocks)
        core = cores[i]
        if core.full:
            continue
        rec = core.step()
        cost, map_reads = core.last_cost
        if rec is not None:
            result.roadmap.append(rec)
        heapq.heappush(clocks, (t + estimate_cycles(cost, map_reads, kin), i))
    return result


@dataclass
class RoadmapCheck:
    """Result of :func:`check_roadmap`."""

    ok: bool
    errors: list
    nodes_per_core: list

    def __bool__(self):
        return self.ok


def check_roadmap(records, plan, *, max_errors=10, models=None):
    """Validate a roadmap against the model (see the module docstring).

    ``records`` is an iterable of ``(core, index, parent, state)`` in roadmap order (state a tuple
    of raw integers). Returns a :class:`RoadmapCheck`; ``ok`` is False with the first
    ``max_errors`` problems described when anything differs.

    ``models``: a list of one model :class:`RrtCore` (or None, made on first use) per core of
    ``plan``, which the check grows as far as the records need and leaves grown. A caller that
    checks several roadmaps of one plan (the architectures of a sweep's cell at one seed) passes
    the same list and runs each core's model once (:mod:`hybrid_rrt.sim.model_cache`). The
    models must be of ``plan``'s configurations: the list's length is checked, its contents are
    the caller's to keep.
    """
    configs = plan.configs if isinstance(plan, ExplorationPlan) else tuple(plan)
    n = len(configs)
    if models is None:
        models = [None] * n
    elif not isinstance(models, list) or len(models) != n:
        raise ValueError(f"Models must be a list of {n} cores or None, not {models!r}")
    expected = [0] * n
    errors = []

    def err(msg):
        if len(errors) < max_errors:
            errors.append(msg)

    for pos, rec in enumerate(records):
        core, index, parent, state = rec
        state = tuple(int(v) for v in state)
        if not 0 <= core < n:
            err(f"record {pos}: core {core} does not exist (n = {n})")
            continue
        if index != expected[core]:
            if index < expected[core]:
                err(f"record {pos}: core {core} node {index} appears again")
            else:
                err(
                    f"record {pos}: core {core} node {index} arrives before node "
                    f"{expected[core]} (order lost or nodes missing)"
                )
            continue
        if models[core] is None:
            models[core] = RrtCore(configs[core])
        model = models[core]
        model.grow(index + 1)
        if index >= len(model.records):
            err(
                f"record {pos}: core {core} node {index} beyond the model's "
                f"{len(model.records)} nodes (capacity {configs[core].capacity})"
            )
            expected[core] += 1
            continue
        want = model.records[index]
        if (int(parent), state) != (want.parent, tuple(want.state)):
            err(
                f"record {pos}: core {core} node {index} is (parent {parent}, state "
                f"{state}), the model says (parent {want.parent}, state {tuple(want.state)})"
            )
        expected[core] += 1
    return RoadmapCheck(not errors, errors, expected)

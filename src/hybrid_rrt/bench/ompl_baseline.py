"""OMPL baseline: wall time of OMPL's geometric RRT to grow a tree of N nodes on our maps.

The paper compares the accelerator with a software RRT. This module runs the same maps and a
comparable robot in OMPL (PyPI ``ompl``, the project's optional dependency ``baseline``, pinned
to 2.0.1, the nanobind bindings) and times ``RRT::solve`` until the tree holds ``nodes``
vertices; :func:`compare` puts that next to our cycle count at the accelerator clock.

**The set-up** (the same for every robot unless said otherwise):

* *Planner*: ``ompl.geometric.RRT`` (plain RRT, one tree), ``setRange(step)`` (the step length,
  1 cell by default like :data:`hybrid_rrt.model.kinematics.DEFAULTS`), ``setGoalBias(0)``,
  no intermediate states. The goal is a single state at the centre of a blocked cell with a
  threshold of 1e-9 cells: no vertex can ever satisfy it, so the tree only grows (our cores
  explore with goal bias 0 too). Nearest neighbours: OMPL's default for the planner
  (``tools::SelfConfig::getDefaultNearestNeighbors``: GNAT for metric spaces, SqrtApprox for
  the non-metric Dubins/Vana-Owen spaces).
* *Termination*: a :class:`ompl.base.PlannerTerminationCondition` built from a Python callable,
  evaluated by RRT once per iteration, that is true once ``1 + valid motions == nodes``. RRT
  adds exactly one vertex per valid motion (without intermediate states), so the tree stops at
  exactly ``nodes`` vertices; this is checked afterwards with ``getPlannerData`` /
  ``PlannerData.numVertices()`` (reported as ``vertices``). Calling ``getPlannerData`` inside
  the condition instead would cost O(n) per iteration.
* *Start*: our core's start for a one-core exploration
  (:func:`hybrid_rrt.model.explore.plan_exploration` with ``n = 1``: the K-means start, the cell
  centre, and for SE2/Dubins/Vana-Owen our start heading).
* *Bounds*: the map, ``[0, X] x [0, Y] (x [0, Z])`` in cells (1 cell = 1.0 unit).
* *State validity*: a Python callable: the state's cell ``floor(x), floor(y)[, floor(z)]`` must
  be inside the grid and free (outside the grid is a collision, as in the gateware).
* *Motion validity* (``motion``):

  - ``"exact"`` (default, straight-line spaces only): a Python ``ompl.base.MotionValidator``
    subclass that walks every cell the segment passes through (Amanatides-Woo, as
    :mod:`hybrid_rrt.model.collision` does in fixed point), so no accepted edge crosses a
    blocked cell, not even a corner. Equivalent to a ``DiscreteMotionValidator`` at infinite
    resolution.
  - ``"discrete"``: OMPL's own C++ ``DiscreteMotionValidator`` (or ``DubinsMotionValidator`` /
    ``VanaOwenMotionValidator`` for those spaces) with
    ``setStateValidityCheckingResolution(resolution / maximum extent)``, i.e. a state check
    at least every ``resolution`` cells (0.5 by default) along the edge. It can clip a
    blocked cell's corner by less than ``resolution``.

**Robots** (``space``):

======================  ==========================  =========================================
our robot               OMPL space                  comparable / not comparable
======================  ==========================  =========================================
differential            ``realvector`` (default):   step 1 cell along the straight line to
                        RealVector(2)               the sample, Euclidean nearest neighbour on
                                                    position, as ours; no heading and no turn
                                                    bound (ours turns at most 0.5 rad a step)
differential            ``se2``: SE2                carries a heading like ours, but OMPL's
                                                    SE2 metric (|dxy| + 0.5 |dyaw|) mixes the
                                                    heading into the nearest search and the
                                                    range, and the heading is not a constraint
differential            ``dubins``: Dubins, turning bounded curvature, forward only, like our
                        radius step / max_turn      turn bound; non-metric distance (SqrtApprox
                        (2 cells), discrete motion  nearest neighbours), curved edges checked
                        check only                  discretely
quadcopter              ``realvector`` (default):   the same model: a 3-D step of 1 cell
                        RealVector(3)               towards the sample
fixedwing               ``realvector`` (default):   position only: no heading, turn, climb or
                        RealVector(3)               flight-path bounds (an approximation)
fixedwing               ``vanaowen``: Vana-Owen     a Dubins airplane: turning radius
                        (Dubins airplane), radius   step / max_turn, pitch within +-max_gamma;
                        step / max_turn, max pitch  no bound on the pitch rate (our max_climb),
                        max_gamma, discrete check   curved edges checked discretely
======================  ==========================  =========================================

**What the time means.** ``seconds`` is the wall time of ``planner.solve(ptc)`` alone
(``time.perf_counter``; setting up the space and planner is reported apart as
``setup_seconds``), single-threaded, on this machine. The validity checks are Python callbacks
(OMPL has no occupancy-grid checker of its own), so the time includes the C++ to Python calls;
``python_calls`` counts them. A C++ checker would be faster: the figure is what a Python user of
OMPL gets, not OMPL's best.

**Seeds.** ``ompl.util.RNG.setSeed(seed + rep)`` before each repetition: in 2.0.1 it reseeds
the generators created afterwards (it logs "Random number generation already started" when it
is not the process's first seed, which is muted here), so every repetition is reproducible.

The command line (``hybrid-rrt bench ompl``, or ``python -m hybrid_rrt.bench.ompl_cli --map map1
--kinematics differential --nodes 10000 --json``; add ``--cycles N`` to compare with our cycle
count at ``--clock-hz``) is :mod:`hybrid_rrt.bench.ompl_cli`.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

from ..checks import check_int
from ..gateware import CLOCK_HZ

if TYPE_CHECKING:
    from ..maps.grid import OccupancyGrid

__all__ = [
    "OMPL_VERSION_WANTED",
    "SPACES",
    "MOTIONS",
    "ompl_version",
    "ompl_time_to_nodes",
    "ompl_tree",
    "compare",
    "check_problem",
    "robot_name",
]

OMPL_VERSION_WANTED = "2.0.1"

#: State spaces offered for each robot; the first is the default.
SPACES = {
    "differential": ("realvector", "se2", "dubins"),
    "quadcopter": ("realvector",),
    "fixedwing": ("realvector", "vanaowen"),
}
_CURVED = ("dubins", "vanaowen")
MOTIONS = ("exact", "discrete")


def _import_ompl():
    try:
        from ompl import base as ob, geometric as og, util as ou
    except ImportError as exc:
        raise ImportError(
            "The OMPL baseline needs the 'ompl' package: pip install "
            f"'hybrid_rrt[baseline]' (ompl=={OMPL_VERSION_WANTED})"
        ) from exc
    return ob, og, ou


def ompl_version() -> str | None:
    """The installed ``ompl`` distribution's version (``None`` if it is not installed)."""
    from importlib import metadata

    try:
        return metadata.version("ompl")
    except metadata.PackageNotFoundError:
        return None


def robot_name(name: str) -> str:
    """The canonical name of the robot ``name`` (an alias or a kinematics name); raises
    :class:`ValueError` for an unknown one."""
    from ..model.kinematics import make_kinematics

    return make_kinematics(name).name


class _Cells:
    """Fast cell look-ups on an occupancy grid: a flat bytes object, 1 = blocked."""

    def __init__(self, grid):
        import numpy as np

        self.dims = grid.ndim
        self.shape = tuple(int(v) for v in grid.shape)
        # blocked is [y, x] or [z, y, x]: C order flattens to x + X * (y + Y * z)
        self.flat = np.ascontiguousarray(grid.blocked, dtype=np.uint8).tobytes()

    def free(self, p):
        """Is the cell holding point ``p`` (floats, x y [z]) inside the grid and free?"""
        X, Y = self.shape[0], self.shape[1]
        i, j = math.floor(p[0]), math.floor(p[1])
        if not (0 <= i < X and 0 <= j < Y):
            return False
        if self.dims == 2:
            return not self.flat[i + X * j]
        k = math.floor(p[2])
        if not 0 <= k < self.shape[2]:
            return False
        return not self.flat[i + X * (j + Y * k)]

    def segment_free(self, p, q):
        """Is every cell the closed segment ``p``-``q`` passes through inside and free?

        An Amanatides-Woo traversal in floating point: from ``p``'s cell, step into the
        neighbour across the nearest cell boundary until the boundary crossing lies beyond
        ``q``. Cells touched only at a corner or an end point are checked too (conservative).
        """
        if not self.free(p):
            return False
        n = self.dims
        cell = [math.floor(v) for v in p]
        steps, tmax, tdelta = [0] * n, [math.inf] * n, [math.inf] * n
        for a in range(n):
            d = q[a] - p[a]
            if d > 0:
                steps[a], tmax[a], tdelta[a] = 1, (cell[a] + 1 - p[a]) / d, 1.0 / d
            elif d < 0:
                steps[a], tmax[a], tdelta[a] = -1, (cell[a] - p[a]) / d, -1.0 / d
        shape, flat = self.shape, self.flat
        X, Y = shape[0], shape[1]
        while True:
            a = min(range(n), key=tmax.__getitem__)
            if tmax[a] > 1.0:
                return True
            cell[a] += steps[a]
            tmax[a] += tdelta[a]
            c = cell[a]
            if not 0 <= c < shape[a]:
                return False
            idx = cell[0] + X * (cell[1] + (Y * cell[2] if n == 3 else 0))
            if flat[idx]:
                return False


def _position_getter(space_name, dims):
    if space_name in ("se2", "dubins"):
        return lambda s: (s.getX(), s.getY())
    if dims == 2:
        return lambda s: (s[0], s[1])
    return lambda s: (s[0], s[1], s[2])


class _Problem:
    """One OMPL problem: space, space information, planner and counters."""

    def __init__(self, grid, kin, *, space, motion, resolution, step, start):
        ob, og, ou = _import_ompl()
        self.ob = ob
        dims = grid.ndim
        self.cells = cells = _Cells(grid)
        self.space_name = space
        bounds = ob.RealVectorBounds(dims)
        for a in range(dims):
            bounds.setLow(a, 0.0)
            bounds.setHigh(a, float(grid.shape[a]))
        turn_radius = None
        if space == "realvector":
            ss = ob.RealVectorStateSpace(dims)
        elif space == "se2":
            ss = ob.SE2StateSpace()
        elif space == "dubins":
            turn_radius = step / kin_float(kin, "max_turn")
            ss = ob.DubinsStateSpace(turn_radius)
        elif space == "vanaowen":
            turn_radius = step / kin_float(kin, "max_turn")
            ss = ob.VanaOwenStateSpace(turn_radius, kin_float(kin, "max_gamma"))
        else:  # pragma: no cover - checked by the caller
            raise AssertionError(space)
        ss.setBounds(bounds)
        self.space = ss
        self.turn_radius = turn_radius
        self.si = si = ob.SpaceInformation(ss)
        position = _position_getter(space, dims)
        # The checker must not refer to this object: the space information holds it (a C++
        # std::function), and a cycle through C++ is invisible to Python's garbage collector.
        counter = self._state_counter = [0]
        free = cells.free

        def is_valid(state):
            counter[0] += 1
            return free(position(state))

        self._is_valid = is_valid  # keep the callables alive as long as the problem
        si.setStateValidityChecker(is_valid)
        extent = ss.getMaximumExtent()
        if motion == "exact":
            self.mv = _ExactMotionValidator(si, cells, position)
            si.setMotionValidator(self.mv)
        else:
            si.setStateValidityCheckingResolution(resolution / extent)
            if space == "dubins":
                self.mv = ob.DubinsMotionValidator(si)
                si.setMotionValidator(self.mv)
            elif space == "vanaowen":
                self.mv = ob.VanaOwenMotionValidator(si)
                si.setMotionValidator(self.mv)
            else:
                self.mv = None  # OMPL's default DiscreteMotionValidator
        si.setup()
        if self.mv is None:
            self.mv = si.getMotionValidator()
        self.motion_validator = (
            type(self.mv).__name__
            if motion == "discrete"
            else "exact cell traversal (Python MotionValidator)"
        )
        self.resolution_fraction = si.getStateValidityCheckingResolution()

        s0 = si.allocState()
        self._set_state(s0, start, dims)
        if not si.isValid(s0):
            raise ValueError(
                f"The start {tuple(round(v, 3) for v in start[:dims])} is not in "
                f"a free cell of map {grid.name!r}"
            )
        goal_cell = _blocked_cell(grid)
        g = si.allocState()
        self._set_state(g, tuple(c + 0.5 for c in goal_cell) + (0.0,) * (len(start) - dims), dims)
        self.goal_cell = goal_cell
        self.pdef = ob.ProblemDefinition(si)
        self.pdef.setStartAndGoalStates(s0, g, 1e-9)
        self._states = (s0, g)
        self.planner = og.RRT(si)
        self.planner.setRange(step)
        self.planner.setGoalBias(0.0)
        self.planner.setIntermediateStates(False)
        self.planner.setProblemDefinition(self.pdef)
        self.planner.setup()
        self.position = position

    def _set_state(self, s, values, dims):
        if self.space_name in ("se2", "dubins"):
            s.setX(values[0])
            s.setY(values[1])
            s.setYaw(values[2] if len(values) > 2 else 0.0)
        elif self.space_name == "vanaowen":
            for a in range(3):
                s[a] = values[a]
            s.setYaw(values[3] if len(values) > 3 else 0.0)
            s.setPitch(values[4] if len(values) > 4 else 0.0)
        else:
            for a in range(dims):
                s[a] = values[a]

    @property
    def state_checks(self):
        return self._state_counter[0]

    def valid_motions(self):
        return self.mv.getValidMotionCount()

    def checked_motions(self):
        return self.mv.getCheckedMotionCount()

    def solve(self, nodes):
        """Run RRT until the tree holds ``nodes`` vertices; returns (wall seconds, status)."""
        iterations = [0]
        target = nodes - 1
        count = self.mv.getValidMotionCount
        if _is_exact(self.mv):
            mv = self.mv

            def done():
                iterations[0] += 1
                return mv.valid >= target
        else:

            def done():
                iterations[0] += 1
                return count() >= target

        ptc = self.ob.PlannerTerminationCondition(done)
        t0 = time.perf_counter()
        status = self.planner.solve(ptc)
        seconds = time.perf_counter() - t0
        self.iterations = iterations[0]
        return seconds, status

    def planner_data(self):
        pd = self.ob.PlannerData(self.si)
        self.planner.getPlannerData(pd)
        return pd


def kin_float(kin, name):
    """A kinematics parameter in float units (cells, radians)."""
    from ..fixed import ANGLE, COORD

    raw = kin.params[name]
    return (COORD if name == "step" else ANGLE).to_float(raw)


def _make_exact_validator_class():
    ob, _, _ = _import_ompl()

    class ExactMotionValidator(ob.MotionValidator):
        """Straight segments checked by exact cell traversal (see :meth:`_Cells.segment_free`).
        Keeps its own counts (the base class's counters are C++-side and not updated)."""

        def __init__(self, si, cells, position):
            super().__init__(si)
            self.cells, self.position = cells, position
            self.checked = 0
            self.valid = 0

        def checkMotion(self, s1, s2, *rest):
            self.checked += 1
            ok = self.cells.segment_free(self.position(s1), self.position(s2))
            if ok:
                self.valid += 1
            return ok

        def getValidMotionCount(self):
            return self.valid

        def getCheckedMotionCount(self):
            return self.checked

    return ExactMotionValidator


_EXACT_CLASS = None


def _ExactMotionValidator(si, cells, position):  # noqa: N802 - acts as the class
    global _EXACT_CLASS
    if _EXACT_CLASS is None:
        _EXACT_CLASS = _make_exact_validator_class()
    return _EXACT_CLASS(si, cells, position)


def _is_exact(mv):
    return _EXACT_CLASS is not None and isinstance(mv, _EXACT_CLASS)


def _blocked_cell(grid):
    """A blocked cell (x, y[, z]) to put the unreachable goal in: the one nearest the far
    corner, or (if nothing is blocked) a cell outside the grid."""
    import numpy as np

    idx = np.argwhere(grid.blocked)
    if len(idx) == 0:
        return tuple(int(s) for s in grid.shape)  # outside: never valid
    xyz = idx[:, ::-1]
    far = np.asarray(grid.shape) - 1
    k = int(np.argmin(((xyz - far) ** 2).sum(axis=1)))
    return tuple(int(v) for v in xyz[k])


def check_problem(grid, kinematics_name, nodes, step, seed, reps, space, motion, resolution):
    """Check one baseline problem before OMPL is imported; returns ``(robot, space, motion)``
    with the defaults filled in. Raises :class:`TypeError` or :class:`ValueError`."""
    from ..maps.grid import OccupancyGrid

    if not isinstance(grid, OccupancyGrid):
        raise TypeError(f"grid must be an OccupancyGrid, not {type(grid).__name__}")
    kin_name = robot_name(kinematics_name)
    check_int(nodes, "nodes", lo=2)
    check_int(reps, "reps", lo=1)
    check_int(seed, "seed", lo=0)
    if (
        not isinstance(step, (int, float))
        or isinstance(step, bool)
        or not step > 0
        or not math.isfinite(step)
    ):
        raise ValueError(f"step must be a positive number of cells, not {step!r}")
    space = SPACES[kin_name][0] if space is None else str(space).lower()
    if space not in SPACES[kin_name]:
        raise ValueError(
            f"space {space!r} does not fit {kin_name} kinematics; choose from "
            f"{', '.join(SPACES[kin_name])}"
        )
    if motion not in MOTIONS:
        raise ValueError(f"motion must be one of {', '.join(MOTIONS)}, not {motion!r}")
    if space in _CURVED and motion == "exact":
        motion = "discrete"  # curved edges: OMPL's own discrete validator
    if not isinstance(resolution, (int, float)) or not 0 < resolution <= 1:
        raise ValueError(f"resolution must be in (0, 1] cells, not {resolution!r}")
    return kin_name, space, motion


def _start_state(grid, kin):
    """Our one-core start (K-means start cell centre, start heading) as floats."""
    from ..model.explore import plan_exploration

    cfg = plan_exploration(grid, kin, 1, seed=1, nodes=2).configs[0]
    return tuple(f.to_float(v) for f, v in zip(kin.formats(), cfg.start))


def _ompl_start(kin_name, space, start):
    """Our float start (x, y[, z], angles...) as the values the OMPL space takes."""
    if space in ("se2", "dubins"):
        return (start[0], start[1], start[2])
    if space == "vanaowen":
        return tuple(start[:5])
    dims = 2 if kin_name == "differential" else 3
    return tuple(start[:dims])


def _seed(ou, seed):
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)  # mute "Random number generation already started"
    try:
        ou.RNG.setSeed(seed)
    finally:
        ou.setLogLevel(level)


def _run(grid, kin_name, nodes, step, seed, space, motion, resolution, start):
    from ..model.kinematics import make_kinematics

    ob, og, ou = _import_ompl()
    kin = make_kinematics(kin_name, step=step)
    if grid.ndim != kin.dims:
        from ..maps.grid import MapError

        raise MapError(
            f"{kin_name} kinematics needs a {kin.dims}-D map; {grid.name!r} is {grid.ndim}-D"
        )
    if start is None:
        start = _start_state(grid, kin)
    _seed(ou, seed)
    t0 = time.perf_counter()
    prob = _Problem(
        grid,
        kin,
        space=space,
        motion=motion,
        resolution=resolution,
        step=step,
        start=_ompl_start(kin_name, space, start),
    )
    setup_s = time.perf_counter() - t0
    seconds, status = prob.solve(nodes)
    return prob, seconds, setup_s, status, start


def ompl_time_to_nodes(
    grid: OccupancyGrid,
    kinematics_name: str,
    nodes: int = 10000,
    step: float = 1.0,
    seed: int = 1,
    reps: int = 3,
    *,
    space: str | None = None,
    motion: str = "exact",
    resolution: float = 0.5,
    start=None,
    log: bool = False,
) -> dict:
    """Wall time of OMPL's geometric RRT to grow a tree of ``nodes`` vertices on ``grid``.

    Parameters: ``grid`` an :class:`~hybrid_rrt.maps.OccupancyGrid` of the robot's dimension;
    ``kinematics_name`` ``differential``, ``quadcopter`` or ``fixedwing`` (or an alias);
    ``step`` the RRT range in cells; ``seed`` the OMPL seed of the first repetition (repetition
    ``r`` uses ``seed + r``); ``space`` one of :data:`SPACES` for the robot (default: the first);
    ``motion`` ``"exact"`` or ``"discrete"`` (curved spaces are always discrete);
    ``resolution`` the discrete check spacing in cells; ``start`` a float state (default: our
    one-core start). ``log`` keeps OMPL's informational messages.

    Returns a JSON-serialisable dict: ``seconds`` (per repetition), ``mean_seconds``,
    ``min_seconds``, ``vertices`` (per repetition, from ``getPlannerData``), counts of the work
    done, the OMPL version, the planner and its settings (see the module docstring).
    """
    kin_name, space, motion = check_problem(
        grid, kinematics_name, nodes, step, seed, reps, space, motion, resolution
    )
    _, _, ou = _import_ompl()
    level = ou.getLogLevel()
    if not log:
        ou.setLogLevel(ou.LOG_WARN)
    reps_out = []
    try:
        for r in range(reps):
            prob, seconds, setup_s, status, start = _run(
                grid, kin_name, nodes, step, seed + r, space, motion, resolution, start
            )
            pd = prob.planner_data()
            checked, valid = prob.checked_motions(), prob.valid_motions()
            reps_out.append(
                {
                    "seed": seed + r,
                    "seconds": seconds,
                    "setup_seconds": setup_s,
                    "vertices": pd.numVertices(),
                    "edges": pd.numEdges(),
                    "iterations": prob.iterations - 1,
                    "motion_checks": checked,
                    "motions_rejected": checked - valid,
                    "state_checks": prob.state_checks,
                    "status": str(status.asString()),
                }
            )
            settings = {
                "state_space": type(prob.space).__name__,
                "space": space,
                "bounds": [[0.0, float(s)] for s in grid.shape],
                "range": prob.planner.getRange(),
                "goal_bias": prob.planner.getGoalBias(),
                "intermediate_states": prob.planner.getIntermediateStates(),
                "goal": {
                    "cell": list(prob.goal_cell),
                    "threshold": 1e-9,
                    "note": "centre of a blocked cell: unreachable",
                },
                "motion": motion,
                "motion_validator": prob.motion_validator,
                "state_validity_checking_resolution": prob.resolution_fraction
                if motion == "discrete"
                else None,
                "check_spacing_cells": resolution if motion == "discrete" else 0.0,
                "turning_radius": prob.turn_radius,
                "nearest_neighbors": "OMPL default (GNAT for metric spaces, SqrtApprox otherwise)",
                "termination": "PlannerTerminationCondition(1 + valid motions >= nodes), "
                "checked every iteration",
                "start": [round(v, 6) for v in _ompl_start(kin_name, space, start)],
            }
            del prob, pd
    finally:
        ou.setLogLevel(level)
    secs = [r["seconds"] for r in reps_out]
    python_calls = [
        r["iterations"] + 1 + r["motion_checks"] * (motion == "exact") + r["state_checks"]
        for r in reps_out
    ]
    return {
        "ompl_version": ompl_version(),
        "planner": "ompl.geometric.RRT",
        "map": grid.name,
        "map_shape": list(grid.shape),
        "kinematics": kin_name,
        "nodes": nodes,
        "step": float(step),
        "reps": reps,
        "seed": seed,
        "seconds": secs,
        "mean_seconds": sum(secs) / len(secs),
        "min_seconds": min(secs),
        "vertices": [r["vertices"] for r in reps_out],
        "reached": all(r["vertices"] == nodes for r in reps_out),
        "python_calls": python_calls,
        "runs": reps_out,
        "settings": settings,
        "comparable": _COMPARABLE[(kin_name, space)],
    }


_COMPARABLE = {
    (
        "differential",
        "realvector",
    ): "step 1 cell towards the sample, Euclidean nearest on position; OMPL has no heading "
    "or turn bound",
    (
        "differential",
        "se2",
    ): "heading carried but unconstrained; SE2 metric mixes heading into nearest search and range",
    (
        "differential",
        "dubins",
    ): "bounded curvature (radius step/max_turn), forward only; non-metric nearest search; "
    "curved edges checked discretely",
    ("quadcopter", "realvector"): "the same model: a 3-D step of 1 cell towards the sample",
    (
        "fixedwing",
        "realvector",
    ): "position only: no heading, turn, climb or flight-path bounds (approximation)",
    (
        "fixedwing",
        "vanaowen",
    ): "Dubins airplane: turning radius step/max_turn, pitch within max_gamma; no pitch-rate "
    "bound; curved edges checked discretely",
}


def ompl_tree(
    grid: OccupancyGrid,
    kinematics_name: str,
    nodes: int = 500,
    step: float = 1.0,
    seed: int = 1,
    *,
    space: str | None = None,
    motion: str = "exact",
    resolution: float = 0.5,
    start=None,
) -> dict:
    """Grow one tree as :func:`ompl_time_to_nodes` does and return it.

    Returns a dict: ``vertices`` (an ``(n, dims)`` float array of positions), ``edges`` (an
    ``(m, 2)`` int array of vertex index pairs, parent first), ``seconds`` and ``settings``
    (space, motion).
    """
    import numpy as np

    kin_name, space, motion = check_problem(
        grid, kinematics_name, nodes, step, seed, 1, space, motion, resolution
    )
    _, _, ou = _import_ompl()
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_WARN)
    try:
        prob, seconds, _, _, _ = _run(
            grid, kin_name, nodes, step, seed, space, motion, resolution, start
        )
        pd = prob.planner_data()
        n = pd.numVertices()
        verts = np.array(
            [prob.position(pd.getVertex(i).getState()) for i in range(n)], dtype=np.float64
        )
        pairs = [(i, j) for i in range(n) for j in pd.getEdges(i)]
        edges = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        start_index = pd.getStartIndex(0)
    finally:
        ou.setLogLevel(level)
    return {
        "vertices": verts,
        "edges": edges,
        "start_index": start_index,
        "seconds": seconds,
        "space": space,
        "motion": motion,
    }


def compare(ours_cycles: float, ompl_seconds: float, clock_hz: float = CLOCK_HZ) -> dict:
    """Our cycle count at ``clock_hz`` next to OMPL's wall time.

    Returns a dict with ``ours_seconds = ours_cycles / clock_hz``, ``ompl_seconds``,
    ``time_ratio = ours_seconds / ompl_seconds`` (below 1: we are faster) and ``speedup =
    ompl_seconds / ours_seconds`` (how many times faster the accelerator is).
    """
    for what, v in (
        ("ours_cycles", ours_cycles),
        ("ompl_seconds", ompl_seconds),
        ("clock_hz", clock_hz),
    ):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"{what} must be a positive finite number, not {v!r}")
    ours_s = ours_cycles / clock_hz
    return {
        "ours_cycles": ours_cycles,
        "clock_hz": float(clock_hz),
        "ours_seconds": ours_s,
        "ompl_seconds": float(ompl_seconds),
        "time_ratio": ours_s / ompl_seconds,
        "speedup": ompl_seconds / ours_s,
    }

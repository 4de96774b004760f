"""hybrid_rrt: parallel RRT accelerators (hierarchical, combinatorial, hybrid) in Amaranth HDL.

The public names, by layer (each documented in its module):

* fixed point: :data:`COORD` (Q24.8), :data:`ANGLE` (Q3.13), :class:`QFormat`;
* maps: :class:`OccupancyGrid`, :func:`load_map`, :func:`builtin_map`, :class:`MapError`;
* golden model: :class:`RrtCore` (``model``), :class:`CoreConfig`, :func:`plan_exploration`,
  :func:`explore`, :func:`check_roadmap`, :func:`make_kinematics`, :class:`Cordic`,
  :class:`BoxTree`;
* scenarios: :class:`Scenario` (map, robot, N, seed as plain data; ``.plan()``);
* gateware (``wiring.Component``\\ s): :class:`RrtSystem`, :class:`WriteNetwork`,
  :class:`RrtCoreGateware` (the core), :class:`HierarchicalNetwork`, :class:`Poll`,
  :class:`StreamFifo`, :class:`WriteArbiter`, :class:`BankedMemory`, :class:`Roadmap`,
  :class:`CordicUnit`, :class:`Sampler`, :class:`BoxTreeUnit`, :class:`CollisionChecker`,
  :class:`Extender`, :class:`MapMemory`;
* planning: :func:`solve_m`, :func:`tag_cores`, :class:`ModelSet`;
* tools: :func:`synthesize` (Yosys resources), :mod:`hybrid_rrt.sim` (cocotb runs).
"""

from .fixed import ANGLE, COORD, QFormat
from .maps import MapError, OccupancyGrid, builtin_map, load_map
from .model import (
    BoxTree,
    CoreConfig,
    Cordic,
    RrtCore,
    check_roadmap,
    explore,
    make_kinematics,
    plan_exploration,
)
from .scenario import Scenario
from .gateware.arbiter import WriteArbiter
from .gateware.boxtree import BoxTreeUnit
from .gateware.collision import CollisionChecker
from .gateware.cordic import CordicUnit
from .gateware.core import RrtCore as RrtCoreGateware
from .gateware.extend import Extender
from .gateware.hierarchy import HierarchicalNetwork
from .gateware.mapmem import MapMemory
from .gateware.poll import Poll
from .gateware.roadmap import BankedMemory, Roadmap
from .gateware.sampler import Sampler
from .gateware.stream_fifo import StreamFifo
from .gateware.system import RrtSystem, WriteNetwork
from .planning import ModelSet, solve_m, tag_cores
from .synth import synthesize

__version__ = "0.1.0"

__all__ = [
    "ANGLE",
    "COORD",
    "QFormat",
    "MapError",
    "OccupancyGrid",
    "builtin_map",
    "load_map",
    "BoxTree",
    "CoreConfig",
    "Cordic",
    "RrtCore",
    "check_roadmap",
    "explore",
    "make_kinematics",
    "plan_exploration",
    "Scenario",
    "WriteArbiter",
    "BoxTreeUnit",
    "CollisionChecker",
    "CordicUnit",
    "RrtCoreGateware",
    "Extender",
    "HierarchicalNetwork",
    "MapMemory",
    "Poll",
    "BankedMemory",
    "Roadmap",
    "Sampler",
    "StreamFifo",
    "RrtSystem",
    "WriteNetwork",
    "ModelSet",
    "solve_m",
    "tag_cores",
    "synthesize",
]

"""The bit-exact golden model of the accelerator (NumPy / integer Python).

It is the definition of what the hardware computes: the gateware is tested against it record by
record. Every part works on raw fixed-point integers (:mod:`hybrid_rrt.fixed`) with the operations
a small datapath has: add, shift, compare, DSP-sized multiplies, table and memory reads.
"""

from .lfsr import Lfsr, TAPS
from .sampler import Region, Sampler
from .cordic import Cordic
from .nearest import BoxGrid, BoxTree, SearchCost
from .collision import check_edge, edge_cells
from .kinematics import Differential, Quadcopter, FixedWing, KINEMATICS, make_kinematics
from .core import CoreConfig, CoreStats, NodeRecord, RrtCore
from .explore import (
    ExplorationPlan,
    Exploration,
    RoadmapCheck,
    plan_exploration,
    explore,
    check_roadmap,
    derive_seed,
    default_capacity,
    tree_share,
)

__all__ = [
    "Lfsr",
    "TAPS",
    "Region",
    "Sampler",
    "Cordic",
    "BoxGrid",
    "BoxTree",
    "SearchCost",
    "check_edge",
    "edge_cells",
    "Differential",
    "Quadcopter",
    "FixedWing",
    "KINEMATICS",
    "make_kinematics",
    "CoreConfig",
    "CoreStats",
    "NodeRecord",
    "RrtCore",
    "ExplorationPlan",
    "Exploration",
    "RoadmapCheck",
    "plan_exploration",
    "explore",
    "check_roadmap",
    "derive_seed",
    "default_capacity",
    "tree_share",
]

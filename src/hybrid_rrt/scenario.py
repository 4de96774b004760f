"""A scenario: everything that fixes an exploration (map, robot, cores, seed), as plain data.

A :class:`Scenario` is what the CLI, the benchmarks and the cocotb testbenches pass around: it
serialises to a small JSON dict and rebuilds the same :class:`~hybrid_rrt.model.ExplorationPlan`
(and so the same per-core configurations) in any process.
"""

from dataclasses import asdict, dataclass, field

from .maps import load_map
from .maps.builtin import BUILTIN_NAMES, builtin_map
from .model.explore import plan_exploration
from .model.kinematics import DEFAULTS, make_kinematics

__all__ = ["Scenario", "MAX_CORES", "MAX_SYSTEM_NODES"]

#: Most cores of one exploration: core ids are 8 bits (``CoreConfig`` and ``RrtCore`` take
#: ids 0 to 255).
MAX_CORES = 256
#: Most roadmap nodes a system can be asked for: its ``target`` and ``count`` are 16 bits.
MAX_SYSTEM_NODES = (1 << 16) - 1


@dataclass(frozen=True)
class Scenario:
    """Map, robot and decomposition of an N-core exploration.

    ``map`` is a built-in name or a file; ``grid`` resamples it; ``levels`` extrudes a 2-D
    map for a 3-D robot; ``kinematics_params`` are float overrides (cells, radians);
    ``seed`` drives the cores' random streams and ``starts_seed`` (default: ``seed``) the
    placement of starts and regions.
    """

    map: str = "map1"
    kinematics: str = "differential"
    n: int = 1
    seed: int = 1
    nodes: int = 10000
    capacity: int | None = None
    starts: str = "kmeans"
    regions: str = "voronoi"
    grid: int | None = None
    levels: int = 8
    kinematics_params: dict = field(default_factory=dict)
    starts_seed: int | None = None

    def to_dict(self):
        return asdict(self)

    @classmethod
    def from_dict(cls, d):
        d = dict(d)
        d["kinematics_params"] = dict(d.get("kinematics_params") or {})
        return cls(**d)

    def make_kinematics(self):
        return make_kinematics(self.kinematics, **self.kinematics_params)

    def make_grid(self, dims):
        if self.map.lower() in BUILTIN_NAMES:
            grid = builtin_map(self.map, dims=dims)
        else:
            grid = load_map(self.map)
        if self.grid is not None:
            cells = self.grid if grid.ndim == 2 else (self.grid, self.grid, grid.shape[2])
            grid = grid.resample(cells)
        if grid.ndim == 2 and dims == 3:
            grid = grid.extrude(self.levels)
        return grid

    def plan(self):
        """The exploration plan (deterministic)."""
        kin = self.make_kinematics()
        grid = self.make_grid(kin.dims)
        return plan_exploration(
            grid,
            kin,
            self.n,
            seed=self.seed,
            starts=self.starts,
            regions=self.regions,
            capacity=self.capacity,
            nodes=self.nodes,
            starts_seed=self.starts_seed,
        )

    @property
    def kinematics_defaults(self):
        return dict(DEFAULTS[make_kinematics(self.kinematics).name])

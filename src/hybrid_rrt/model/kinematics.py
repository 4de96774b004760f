"""Kinematic extension of the three robots, in fixed point (bit-exact definitions).

Every state is a tuple of raw integers: positions Q24.8 (cells), angles Q3.13 (radians). The
extension moves a fixed step ``L`` (raw Q24.8) from the nearest node ``n`` towards the sample
``s`` (a position), using the CORDIC of :mod:`hybrid_rrt.model.cordic`. ``clamp(v, a)`` limits
``v`` to ``[-a, a]``; ``wrap`` is :func:`hybrid_rrt.fixed.wrap_angle`.

**Differential drive** (``differential``), state ``(x, y, theta)``, F = 3, bounded turn per step::

    phi, _  = vector(sx - x, sy - y)
    theta'  = wrap(theta + clamp(wrap(phi - theta), max_turn))
    (cx, cy) = rotate(L, theta')
    new = (x + cx, y + cy, theta')

**Quad-copter** (``quadcopter``), state ``(x, y, z)``, F = 3, a 3-D step towards the sample::

    psi, rxy = vector(sx - x, sy - y)          # azimuth and horizontal distance
    gam, _   = vector(rxy, sz - z)             # elevation, in [-pi/2, pi/2]
    (h, v)   = rotate(L, gam)
    (cx, cy) = rotate(h, psi)
    new = (x + cx, y + cy, z + v)

**Fixed-wing aircraft** (``fixedwing``), state ``(x, y, z, psi, gamma)`` (heading and flight-path
angle), F = 5, bounded turn and climb per step, bounded flight-path angle::

    psi_d, rxy = vector(sx - x, sy - y)
    gam_d, _   = vector(rxy, sz - z)
    psi'   = wrap(psi + clamp(wrap(psi_d - psi), max_turn))
    gamma' = gamma + clamp(clamp(gam_d, max_gamma) - gamma, max_climb)
    (h, v)   = rotate(L, gamma')
    (cx, cy) = rotate(h, psi')
    new = (x + cx, y + cy, z + v, psi', gamma')

The CORDIC operation count per extension (2 for differential, 4 for the others) is what the
gateware's iterative CORDIC spends cycles on.
"""

from ..fixed import ANGLE, COORD, HALF_PI, PI, wrap_angle
from .cordic import Cordic

__all__ = ["Kinematics", "Differential", "Quadcopter", "FixedWing", "KINEMATICS", "make_kinematics"]


def _clamp(v, a):
    return -a if v < -a else a if v > a else v


def _raw_param(value, fmt, what, lo, hi):
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"{what.capitalize()} must be a raw {fmt!r} integer, not {value!r}")
    if not lo <= value <= hi:
        raise ValueError(
            f"{what.capitalize()} must be between {fmt.to_float(lo):g} and "
            f"{fmt.to_float(hi):g} ({lo} to {hi} raw {fmt!r}), not {value}"
        )
    return value


class Kinematics:
    """Base class: a robot model with a fixed step length.

    Subclasses define :attr:`name`, :attr:`fields` (state component names), :attr:`angle_fields`
    and :attr:`dims` (2 or 3 spatial axes).
    """

    name: str | None = None
    fields: tuple[str, ...] = ()
    angle_fields: tuple[str, ...] = ()
    dims = 2
    cordic_ops = 0

    def __init__(self, step, *, cordic=None):
        self._cordic = cordic if cordic is not None else Cordic()
        if not isinstance(self._cordic, Cordic):
            raise TypeError(f"CORDIC must be a Cordic, not {self._cordic!r}")
        # Below 1 LSB nothing moves; the CORDIC rotation input bounds it from above, and the
        # collision traversal's 9 x 14-bit products need it below 2**14 too.
        limit = min(self._cordic.rotate_limit, 1 << 14) - 1
        self._step = _raw_param(step, COORD, "step", 1, limit)

    @property
    def step(self):
        return self._step

    @property
    def cordic(self):
        return self._cordic

    @property
    def dof(self):
        """Degrees of freedom F: the number of state components."""
        return len(self.fields)

    @property
    def params(self):
        """Raw parameters as a dict (for manifests and the gateware)."""
        return {"step": self._step}

    def position(self, state):
        return tuple(state[: self.dims])

    def formats(self):
        """Fixed-point format of each state component."""
        return tuple(ANGLE if f in self.angle_fields else COORD for f in self.fields)

    def check_state(self, state, what="state"):
        if len(state) != len(self.fields):
            raise ValueError(
                f"A {self.name} {what} has {len(self.fields)} components "
                f"({', '.join(self.fields)}), not {len(state)}"
            )
        out = []
        for v, f, fmt in zip(state, self.fields, self.formats()):
            v = fmt.check(v, f"{what} {f}")
            if fmt is ANGLE and not -PI <= v <= PI:
                raise ValueError(
                    f"{what.capitalize()} {f} must lie in [-pi, pi], not "
                    f"{ANGLE.to_float(v):.5f} rad"
                )
            out.append(v)
        return tuple(out)

    def initial_state(self, position, heading=0):
        """A state at ``position``: heading (theta or psi) ``heading`` raw, other angles zero."""
        extra = len(self.fields) - self.dims
        if extra == 0:
            return tuple(position)
        return tuple(position) + (heading,) + (0,) * (extra - 1)

    def extend(self, node, sample):
        raise NotImplementedError

    def __eq__(self, other):
        return (
            type(other) is type(self)
            and other.params == self.params
            and other.cordic == self.cordic
        )

    def __hash__(self):
        return hash((type(self), tuple(sorted(self.params.items())), self._cordic))

    def __repr__(self):
        args = ", ".join(f"{k}={v}" for k, v in self.params.items())
        return f"{type(self).__name__}({args})"


class Differential(Kinematics):
    """Differential-drive ground robot: ``(x, y, theta)``, turn bounded by ``max_turn``."""

    name = "differential"
    fields = ("x", "y", "theta")
    angle_fields = ("theta",)
    dims = 2
    cordic_ops = 2

    def __init__(self, step, max_turn, *, cordic=None):
        super().__init__(step, cordic=cordic)
        self._max_turn = _raw_param(max_turn, ANGLE, "max turn", 0, PI)

    @property
    def max_turn(self):
        return self._max_turn

    @property
    def params(self):
        return {"step": self._step, "max_turn": self._max_turn}

    def extend(self, node, sample):
        x, y, theta = node
        c = self._cordic
        phi, _ = c.vector(sample[0] - x, sample[1] - y)
        theta2 = wrap_angle(theta + _clamp(wrap_angle(phi - theta), self._max_turn))
        cx, cy = c.rotate(self._step, theta2)
        return (x + cx, y + cy, theta2)


class Quadcopter(Kinematics):
    """Quad-copter: ``(x, y, z)``, a straight 3-D step towards the sample."""

    name = "quadcopter"
    fields = ("x", "y", "z")
    angle_fields = ()
    dims = 3
    cordic_ops = 4

    def extend(self, node, sample):
        x, y, z = node
        c = self._cordic
        psi, rxy = c.vector(sample[0] - x, sample[1] - y)
        gam, _ = c.vector(rxy, sample[2] - z)
        h, v = c.rotate(self._step, gam)
        cx, cy = c.rotate(h, psi)
        return (x + cx, y + cy, z + v)


class FixedWing(Kinematics):
    """Fixed-wing aircraft: ``(x, y, z, psi, gamma)``, bounded turn, climb and flight-path angle."""

    name = "fixedwing"
    fields = ("x", "y", "z", "psi", "gamma")
    angle_fields = ("psi", "gamma")
    dims = 3
    cordic_ops = 4

    def __init__(self, step, max_turn, max_climb, max_gamma, *, cordic=None):
        super().__init__(step, cordic=cordic)
        self._max_turn = _raw_param(max_turn, ANGLE, "max turn", 0, PI)
        self._max_climb = _raw_param(max_climb, ANGLE, "max climb", 0, HALF_PI)
        self._max_gamma = _raw_param(max_gamma, ANGLE, "max flight-path angle", 0, HALF_PI - 1)

    @property
    def max_turn(self):
        return self._max_turn

    @property
    def max_climb(self):
        return self._max_climb

    @property
    def max_gamma(self):
        return self._max_gamma

    @property
    def params(self):
        return {
            "step": self._step,
            "max_turn": self._max_turn,
            "max_climb": self._max_climb,
            "max_gamma": self._max_gamma,
        }

    def check_state(self, state, what="state"):
        state = super().check_state(state, what)
        if abs(state[4]) > self._max_gamma:
            raise ValueError(
                f"{what.capitalize()} gamma {ANGLE.to_float(state[4]):.5f} rad "
                f"exceeds the flight-path bound "
                f"{ANGLE.to_float(self._max_gamma):.5f} rad"
            )
        return state

    def extend(self, node, sample):
        x, y, z, psi, gamma = node
        c = self._cordic
        psi_d, rxy = c.vector(sample[0] - x, sample[1] - y)
        gam_d, _ = c.vector(rxy, sample[2] - z)
        psi2 = wrap_angle(psi + _clamp(wrap_angle(psi_d - psi), self._max_turn))
        gamma2 = gamma + _clamp(_clamp(gam_d, self._max_gamma) - gamma, self._max_climb)
        h, v = c.rotate(self._step, gamma2)
        cx, cy = c.rotate(h, psi2)
        return (x + cx, y + cy, z + v, psi2, gamma2)


KINEMATICS = {k.name: k for k in (Differential, Quadcopter, FixedWing)}

#: Defaults in float units (cells, radians) per robot, used by the CLI and the benchmarks.
DEFAULTS = {
    "differential": {"step": 1.0, "max_turn": 0.5},
    "quadcopter": {"step": 1.0},
    "fixedwing": {"step": 1.0, "max_turn": 0.35, "max_climb": 0.2, "max_gamma": 0.5},
}


def make_kinematics(name, *, cordic=None, **overrides):
    """A robot by name with float parameters (cells, radians); missing ones take defaults."""
    from ..fixed import angle, coord

    key = str(name).lower().replace("-", "").replace("_", "")
    aliases = {
        "diff": "differential",
        "differentialdrive": "differential",
        "quad": "quadcopter",
        "quadrotor": "quadcopter",
        "fixedwingaircraft": "fixedwing",
        "fwa": "fixedwing",
        "plane": "fixedwing",
    }
    key = aliases.get(key, key)
    if key not in KINEMATICS:
        raise ValueError(f"Unknown kinematics {name!r}; choose from {', '.join(KINEMATICS)}")
    params = dict(DEFAULTS[key])
    for k, v in overrides.items():
        if v is None:
            continue
        if k not in params:
            raise ValueError(
                f"{key} kinematics has no parameter {k!r} (it has {', '.join(params)})"
            )
        params[k] = v
    raw = {
        k: (coord(v, what=k) if k == "step" else angle(v, what=k.replace("_", " ")))
        for k, v in params.items()
    }
    cls = KINEMATICS[key]
    if key == "quadcopter":
        return cls(raw["step"], cordic=cordic)
    if key == "differential":
        return cls(raw["step"], raw["max_turn"], cordic=cordic)
    return cls(raw["step"], raw["max_turn"], raw["max_climb"], raw["max_gamma"], cordic=cordic)

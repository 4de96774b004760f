"""Designs the CLI builds, and their manifests (parameters, ports, bit layouts).

:func:`make_design` turns a :class:`~hybrid_rrt.scenario.Scenario` and an architecture name into
an Amaranth component with a module name; :func:`manifest` describes it as JSON-able data: its
parameters, every port (name, direction, width as the Verilog has them), and the bit layout of
structured ports (``config``, node records) so software can pack and unpack them.
"""

import itertools

from amaranth import Shape
from amaranth.lib import wiring

from .gateware.collision_port import DEFAULT_COLLISION_SHARE
from .gateware.cordic import DEFAULT_UNROLL
from .gateware.regmap import layout_fields
from .planning.models import ARCHS
from .scenario import Scenario

__all__ = ["ARCHITECTURES", "make_design", "manifest", "layout_fields", "port_list"]

#: What ``make_design`` builds: one core, or a system of one of the three architectures.
ARCHITECTURES = ("core",) + ARCHS


def port_list(component):
    """Ports of a converted component as ``[{name, direction, width}]`` (plus clk and rst),
    named as the Verilog names them: path parts and array indices joined by ``__``
    (``seeds: In(32).array(4)`` is ``seeds__0`` .. ``seeds__3``)."""
    ports = [
        {"name": "clk", "direction": "input", "width": 1},
        {"name": "rst", "direction": "input", "width": 1},
    ]
    for path, member in component.signature.members.flatten():
        if not member.is_port:
            continue
        width = Shape.cast(member.shape).width
        base = "__".join(str(p) for p in path)
        for index in itertools.product(*(range(d) for d in member.dimensions)):
            ports.append(
                {
                    "name": "__".join([base, *(str(i) for i in index)]),
                    "direction": "input" if member.flow == wiring.In else "output",
                    "width": width,
                }
            )
    return ports


def make_design(
    arch,
    scenario,
    *,
    m=None,
    unroll=DEFAULT_UNROLL,
    core_bits=None,
    instrument=False,
    comb_cores=None,
    cordic_share=None,
    collision_share=DEFAULT_COLLISION_SHARE,
    search=None,
):
    """``(component, module_name, plan)`` of architecture ``arch`` for ``scenario``
    (``collision_share``: cores per collision checker of a system; ``search``: the cores'
    nearest search, :class:`~hybrid_rrt.gateware.core.RrtCore`'s)."""
    if arch not in ARCHITECTURES:
        raise ValueError(f"Architecture must be one of {', '.join(ARCHITECTURES)}, not {arch!r}")
    if not isinstance(scenario, Scenario):
        raise TypeError(f"Scenario must be a Scenario, not {scenario!r}")
    plan = scenario.plan()
    if arch == "core":
        from .gateware.core import RrtCore

        cfg = plan.configs[0]
        comp = RrtCore.from_config(
            cfg, unroll=unroll, core_bits=core_bits, instrument=instrument, search=search
        )
        return comp, "rrt_core", plan
    from .gateware.system import RrtSystem

    comp = RrtSystem(
        plan,
        arch=arch,
        m=m,
        unroll=unroll,
        comb_cores=comb_cores,
        cordic_share=cordic_share,
        collision_share=collision_share,
        search=search,
    )
    return comp, f"rrt_{arch}", plan


def manifest(comp, name, plan, arch, scenario, **extra):
    """A JSON-able description of a generated design."""
    from .gateware.core import config_layout

    kin = plan.kinematics
    out = {
        "design": arch,
        "top": name,
        "generator": "hybrid_rrt",
        "scenario": scenario.to_dict(),
        "kinematics": {
            "name": kin.name,
            "fields": list(kin.fields),
            "dof": kin.dof,
            "params_raw": kin.params,
        },
        "map": {
            "name": plan.grid.name,
            "shape": list(plan.grid.shape),
            "storage_shape": list(plan.grid.storage_shape),
            "resolution_m": plan.grid.resolution,
            "bram": plan.grid.bram,
        },
        "formats": {
            "coordinate": "Q24.8 (32-bit two's complement, 1.0 = one cell)",
            "angle": "Q3.13 (16-bit two's complement, radians)",
        },
        "ports": port_list(comp),
        "config_layout": layout_fields(config_layout(kin)),
    }
    rec = getattr(comp, "record_layout", None)
    if rec is not None:
        out["record_layout"] = layout_fields(rec)
    out["cores"] = [
        {
            "core": c.core_id,
            "seed": c.seed,
            "start": list(c.start),
            "region_lo": list(c.region.lo),
            "region_hi": list(c.region.hi),
            "capacity": c.capacity,
            "boxes": {
                "origin": list(c.boxes.origin),
                "shift": c.boxes.shift,
                "dims": list(c.boxes.dims),
            },
        }
        for c in plan.configs
    ]
    out.update(extra)
    return out

"""gateware.bundle: components converted apart and instantiated by name are the same design.

A parent with two components inline, and the same parent with the components as one
``bundle_instance`` beside the bundle's own Verilog (``sim.verilog.with_modules``), are proved
equal by Yosys (flattened, ``equiv_induct``: test_sim_share's proof); a bundle of other
components (one constant changed) is rejected by the same proof. So are a bundle whose two
components of one design are instances of one module converted once, and one whose module is
of another design. The systems' simulation builds
(``sim.hdl.system_build``) use this for their cores and are checked against the golden model by
the cocotb tests.
"""

import re

import pytest
from amaranth import Module
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out
from test_sim_share import Unit, _equivalent

from hybrid_rrt.gateware.bundle import ComponentBundle, bundle_instance, component_instance
from hybrid_rrt.sim.verilog import ports, with_modules
from hybrid_rrt.verilog import emit_verilog

UNITS = {"u0": (0, 1), "u1": (-300, 5)}


def units(**changed):
    return {name: Unit(*changed.get(name, args)) for name, args in UNITS.items()}


class Parent(wiring.Component):
    """Drives each unit from ``a`` and reads its outputs; ``module``: the units are an
    instance of that module (their bundle) instead of submodules."""

    a: In(8)
    y0: Out(12)
    y1: Out(12)
    acc0: Out(8)
    acc1: Out(8)

    def __init__(self, units, module=None):
        self.units, self._module = units, module
        super().__init__()

    def elaborate(self, platform):
        m = Module()
        if self._module is not None:
            m.submodules.units = bundle_instance(self._module, self.units)
        for i, (name, u) in enumerate(self.units.items()):
            if self._module is None:
                m.submodules[name] = u
            m.d.comb += [
                u.a.eq(self.a + i),
                getattr(self, f"y{i}").eq(u.y),
                getattr(self, f"acc{i}").eq(u.acc),
            ]
        return m


def bundled(parent_units, bundle_units):
    parent = Parent(parent_units, module="bundle")
    return with_modules(
        emit_verilog(parent, "top"), emit_verilog(ComponentBundle(bundle_units), "bundle")
    )


def test_the_bundle_is_the_inline_design():
    assert _equivalent(emit_verilog(Parent(units()), "top"), bundled(units(), units()))


def test_the_proof_rejects_a_bundle_of_other_components():
    mutant = bundled(units(), units(u1=(-299, 5)))
    assert not _equivalent(emit_verilog(Parent(units()), "top"), mutant)


def with_unit_modules(parent_units, module_args):
    """The parent over a bundle whose units are instances of module ``unit``, converted from
    ``Unit(*module_args)``."""
    parent = Parent(parent_units, module="bundle")
    bundle = ComponentBundle(parent_units, modules=dict.fromkeys(parent_units, "unit"))
    text = with_modules(emit_verilog(parent, "top"), emit_verilog(bundle, "bundle"))
    return with_modules(text, emit_verilog(Unit(*module_args), "unit"))


def test_units_of_one_design_are_instances_of_one_module():
    same = {"u0": Unit(0, 1), "u1": Unit(0, 1)}
    text = with_unit_modules(same, (0, 1))
    assert len(re.findall(r"^  unit (u0|u1) \(", text, re.M)) == 2
    assert _equivalent(emit_verilog(Parent(same), "top"), text)


def test_the_proof_rejects_a_unit_module_of_another_design():
    same = {"u0": Unit(0, 1), "u1": Unit(0, 1)}
    assert not _equivalent(emit_verilog(Parent(same), "top"), with_unit_modules(same, (1, 1)))


def test_a_component_instance_has_the_tops_port_names():
    u = Unit(0, 1)
    text = emit_verilog(u, "unit")
    inst = component_instance("unit", u)
    assert (
        set(inst.ports)
        == {n for _, _, n in ports(text, "unit")}
        == {"clk", "rst", "a", "y", "t", "acc"}
    )


class Arrayed(wiring.Component):
    """An array member of a flipped port group (as the pipelined CORDIC's ``port``): ``a`` is
    its input, ``y`` its output."""

    port: In(wiring.Signature({"a": Out(4), "y": In(4)})).array(2)

    def elaborate(self, platform):
        m = Module()
        for p in self.port:
            m.d.sync += p.y.eq(p.a + 1)
        return m


def test_an_array_member_passes_through():
    text = emit_verilog(ComponentBundle({"x": Arrayed()}), "bundle")
    names = {n for _, _, n in ports(text, "bundle")}
    assert names == {
        "clk",
        "rst",
        "x__port__0__a",
        "x__port__0__y",
        "x__port__1__a",
        "x__port__1__y",
    }


def test_ports_are_the_components_ports_under_their_names():
    us = units()
    text = emit_verilog(ComponentBundle(us), "bundle")
    names = {n for _, _, n in ports(text, "bundle")}
    assert names == {"clk", "rst"} | {f"{u}__{p}" for u in us for p in ("a", "y", "t", "acc")}
    inst = bundle_instance("bundle", us)
    assert set(inst.ports) == names
    assert {d for _, d in inst.ports.values()} == {"i", "o"}


def test_with_modules_keeps_one_top():
    text = bundled(units(), units())
    assert len(re.findall(r"^\(\* top = 1 \*\)$", text, re.M)) == 1
    assert text.count("/* Generated by") == 1
    with pytest.raises(
        ValueError,
        match=r"^The library is not one Amaranth design \(it must have one top module\)$",
    ):
        with_modules(text, "module x;\nendmodule\n")


def test_errors():
    with pytest.raises(
        TypeError, match=r"^Components must be a mapping of names to components, not \[\]$"
    ):
        ComponentBundle([])
    with pytest.raises(ValueError, match=r"^A bundle needs at least one component$"):
        ComponentBundle({})
    with pytest.raises(
        ValueError,
        match=r"^A bundled component's name must be an identifier without '__', not 'a__b'$",
    ):
        ComponentBundle({"a__b": Unit(0, 1)})
    with pytest.raises(TypeError, match=r"^Component 'u' must be a wiring.Component, not 3$"):
        bundle_instance("bundle", {"u": 3})
    with pytest.raises(TypeError, match=r"^Module must be a module name, not 7$"):
        bundle_instance(7, units())
    with pytest.raises(ValueError, match=r"^Module must be a non-empty module name$"):
        bundle_instance("", units())
    with pytest.raises(ValueError, match=r"^Module 'm' is given for 'u2', not a component$"):
        ComponentBundle(units(), modules={"u2": "m"})
    with pytest.raises(ValueError, match=r"^Component 'u0' needs a module name, not ''$"):
        ComponentBundle(units(), modules={"u0": ""})
    with pytest.raises(TypeError, match=r"^Component must be a wiring.Component, not 3$"):
        component_instance("unit", 3)
    with pytest.raises(ValueError, match=r"^Module must be a non-empty module name$"):
        component_instance("", Unit(0, 1))

"""Components converted once and instantiated by name: :class:`ComponentBundle`,
:func:`bundle_instance` and :func:`component_instance`.

Amaranth elaborates and converts every instance of a component again: the 64 cores of a system
are most of its conversion time (about two minutes at N = 64), and the three architectures of
one plan convert the same 64 cores three times. A :class:`ComponentBundle` is a set of
components as one module whose ports are theirs, each under its name (``core7__nodes__valid``:
the names Amaranth gives a component's flattened signature, prefixed); converted on its own, its
Verilog can be kept and reused. :func:`bundle_instance` is the ``Instance`` of that module that
a parent elaborates in place of the components: it connects the bundle's ports to the
components' own port signals, so the parent's logic around them is the same. The Verilog of the
parent and of the bundle, side by side, is then the design (for a simulator; synthesis keeps
the components inline). Inside a bundle, components of one design (a system's cores, their
number and box origin made inputs) can be instances of one module converted once
(``ComponentBundle(..., modules=...)``, :func:`component_instance`).
"""

from __future__ import annotations

from collections.abc import Mapping

from amaranth import ClockSignal, Instance, Module, ResetSignal, Value
from amaranth.lib import wiring
from amaranth.lib.wiring import In, Out

from .unused import mark_used

__all__ = ["ComponentBundle", "bundle_instance", "component_instance"]


def _check(components):
    if not isinstance(components, Mapping):
        raise TypeError(f"Components must be a mapping of names to components, not {components!r}")
    if not components:
        raise ValueError("A bundle needs at least one component")
    for name, c in components.items():
        if not isinstance(name, str) or not name.isidentifier() or "__" in name:
            raise ValueError(
                f"A bundled component's name must be an identifier without '__', not {name!r}"
            )
        if not isinstance(c, wiring.Component):
            raise TypeError(f"Component {name!r} must be a wiring.Component, not {c!r}")
    return dict(components)


class ComponentBundle(wiring.Component):
    """``components`` (a mapping of names to :class:`~amaranth.lib.wiring.Component`) as one
    module: member ``name`` of the bundle's signature is ``Out(component.signature)``, so the
    bundle's port ``<name>__<port>`` is the component's port ``<port>``, in its direction. The
    components share the bundle's ``sync`` domain.

    ``modules`` (a mapping of some of the names to Verilog module names): those components are
    not elaborated here but instantiated (:func:`component_instance`), each as module
    ``modules[name]``, which must be the Verilog of a component of the same design converted
    as that top module. Components that are one design (the cores of a system that differ only
    in inputs) are so converted once and instantiated many times."""

    def __init__(
        self,
        components: Mapping[str, wiring.Component],
        modules: Mapping[str, str] | None = None,
    ) -> None:
        components = _check(components)
        modules = dict(modules or {})
        for name, module in modules.items():
            if name not in components:
                raise ValueError(f"Module {module!r} is given for {name!r}, not a component")
            if not isinstance(module, str) or not module:
                raise ValueError(f"Component {name!r} needs a module name, not {module!r}")
        self._components = components
        self._modules = modules
        super().__init__({n: Out(c.signature) for n, c in self._components.items()})

    def elaborate(self, platform):
        m = Module()
        # port by port (wiring.connect cannot pass an array member through a flipped one)
        ours = {path: value for path, _, value in self.signature.flatten(self)}
        for name, c in self._components.items():
            if name in self._modules:
                m.submodules[name] = component_instance(self._modules[name], c)
                mark_used(c)  # its logic is the module's
            else:
                m.submodules[name] = c
            for path, member, value in c.signature.flatten(c):
                mine = ours[(name,) + tuple(path)]
                m.d.comb += value.eq(mine) if member.flow == In else mine.eq(value)
        return m


def bundle_instance(
    module: str, components: Mapping[str, wiring.Component], *, reset: Value | None = None
) -> Instance:
    """An ``Instance`` of module ``module``, the Verilog of
    ``ComponentBundle(components)`` converted as ``module`` (with the same names and
    signatures), whose ports drive and read the components' own port signals: elaborate it in
    place of the components (which are then not elaborated here). The clock is the ``sync``
    domain's; the reset is the ``sync`` domain's, or with ``reset`` (a 1-bit value) that
    as well, as a ``ResetInserter(reset)`` would add to the components."""
    components = _check(components)
    _check_module(module)
    rst = ResetSignal() if reset is None else ResetSignal() | reset
    ports: dict[str, Value] = {"i_clk": ClockSignal(), "i_rst": rst}
    for name, c in components.items():
        ports |= _ports(c, (name,))
    return Instance(module, **ports)


def component_instance(module: str, component: wiring.Component) -> Instance:
    """An ``Instance`` of module ``module``, the Verilog of a component of ``component``'s
    design converted as that top module (Amaranth names a top's ports by the paths of its
    flattened signature, ``nodes__valid``), connected to ``component``'s own port signals:
    elaborate it in place of the component. Clock and reset are the ``sync`` domain's."""
    if not isinstance(component, wiring.Component):
        raise TypeError(f"Component must be a wiring.Component, not {component!r}")
    _check_module(module)
    return Instance(module, i_clk=ClockSignal(), i_rst=ResetSignal(), **_ports(component, ()))


def _check_module(module):
    if not isinstance(module, str):
        raise TypeError(f"Module must be a module name, not {module!r}")
    if not module:
        raise ValueError("Module must be a non-empty module name")


def _ports(component, prefix):
    ports = {}
    for path, member, value in component.signature.flatten(component):
        port = "__".join(map(str, (*prefix, *path)))
        ports[("i_" if member.flow == In else "o_") + port] = Value.cast(value)
    return ports

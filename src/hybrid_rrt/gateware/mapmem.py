"""The map in block RAM: one bit per cell, read ports for the cores, optionally a load port.

:class:`MapMemory` holds one copy of an :class:`~hybrid_rrt.maps.OccupancyGrid` (padding to
powers of two blocked, see :meth:`~hybrid_rrt.maps.OccupancyGrid.storage_words`) with ``ports``
synchronous read ports; a true dual-port block RAM gives two cores one port each.

With ``writable=True`` the memory also has a ``load`` port (one cell per cycle: ``addr``,
``data``, ``en``) that shares block RAM port 0 with the first core: while ``load.en`` is high
port 0's address is the load address and the cell is written; otherwise port 0 is the core's
read port, as without it. So a loadable map costs no block RAM (Yosys maps the write port and
read port 0 onto one read/write port of the same RAMB18/RAMB36), only the address multiplexer.
The grid given is the initial content (the map after configuration) and fixes the size; any map
of the same storage shape can be loaded. Load only while the cores are stopped (the load port
takes port 0 from the first core): :class:`~.axi.RrtAxiLite` refuses map writes while busy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from amaranth import Module, Mux, Signal
from amaranth.lib import wiring
from amaranth.lib.memory import Memory
from amaranth.lib.wiring import In, Out

from ..checks import check_int

if TYPE_CHECKING:
    from ..maps.grid import OccupancyGrid

__all__ = ["MapMemory", "MapPort", "MapLoadPort", "map_port_signature", "map_load_signature"]


class _AddrSignature(wiring.Signature):
    """A map port's signature, sized by the address width ``addr_bits`` (checked first)."""

    _kind = ""

    def __init__(self, addr_bits: int, members: dict[str, Any]) -> None:
        self._addr_bits = addr_bits
        super().__init__(members)

    @staticmethod
    def _check(addr_bits):
        return check_int(addr_bits, "Address bits", lo=1)

    @property
    def addr_bits(self):
        return self._addr_bits

    def __eq__(self, other):
        return type(other) is type(self) and other.addr_bits == self.addr_bits

    def __hash__(self):
        return hash((type(self), self._addr_bits))

    def __repr__(self):
        return f"{self._kind}.Signature({self._addr_bits})"


class MapPort:
    """A map read port (see :class:`MapPort.Signature`)."""

    class Signature(_AddrSignature):
        """A synchronous map read port, seen from the reader (a core's collision checker):
        ``addr`` and ``en`` out, ``data`` (the cell's bit, blocked = 1) in, one cycle after the
        address while ``en``.

        Parameters
        ----------
        addr_bits : int
            Address width (positive): a cell's storage address (see
            :meth:`~hybrid_rrt.maps.OccupancyGrid.storage_words`).
        """

        _kind = "MapPort"

        def __init__(self, addr_bits):
            addr_bits = self._check(addr_bits)
            super().__init__(addr_bits, {"addr": Out(addr_bits), "en": Out(1), "data": In(1)})


class MapLoadPort:
    """A map load port (see :class:`MapLoadPort.Signature`)."""

    class Signature(_AddrSignature):
        """A map load port, seen from the loader: write cell ``addr`` with ``data`` when
        ``en`` (one cell per cycle).

        Parameters
        ----------
        addr_bits : int
            Address width (positive).
        """

        _kind = "MapLoadPort"

        def __init__(self, addr_bits):
            addr_bits = self._check(addr_bits)
            super().__init__(addr_bits, {"addr": Out(addr_bits), "data": Out(1), "en": Out(1)})


def map_port_signature(addr_bits: int) -> MapPort.Signature:
    """``MapPort.Signature(addr_bits)``, the core's side of a map read port (the name of
    earlier versions)."""
    return MapPort.Signature(addr_bits)


def map_load_signature(addr_bits: int) -> MapLoadPort.Signature:
    """``MapLoadPort.Signature(addr_bits)``, the loader's side of a map load port (the name
    of earlier versions)."""
    return MapLoadPort.Signature(addr_bits)


class MapMemory(wiring.Component):
    """One map copy with ``ports`` read ports ``port0``, ``port1``, ... (``In(``
    :class:`MapPort.Signature` ``)``: connect them to cores' ``map`` interfaces) and, if
    ``writable``, a ``load`` port (``In(`` :class:`MapLoadPort.Signature` ``)``) sharing port
    0."""

    def __init__(self, grid: OccupancyGrid, *, ports: int = 1, writable: bool = False) -> None:
        ports = check_int(ports, "Ports")
        if ports not in (1, 2):
            raise ValueError(f"Ports must be 1 or 2 (a block RAM has two), not {ports!r}")
        if not isinstance(writable, bool):
            raise TypeError(f"Writable must be a bool, not {writable!r}")
        self._grid = grid
        self._ports = ports
        self._writable = writable
        bits = grid.storage_words()
        self._depth = len(bits)
        self._addr_bits = max(1, (self._depth - 1).bit_length())
        members = {f"port{k}": In(MapPort.Signature(self._addr_bits)) for k in range(ports)}
        if writable:
            members["load"] = In(MapLoadPort.Signature(self._addr_bits))
        super().__init__(members)

    @property
    def addr_bits(self):
        return self._addr_bits

    @property
    def depth(self):
        """Cells stored (the grid's padded storage size)."""
        return self._depth

    @property
    def writable(self):
        return self._writable

    def elaborate(self, platform):
        m = Module()
        m.submodules.mem = mem = Memory(shape=1, depth=self._depth, init=self._grid.storage_words())
        for k in range(self._ports):
            port = getattr(self, f"port{k}")
            rd = mem.read_port()
            addr = port.addr
            if k == 0 and self._writable:
                addr = Signal(self._addr_bits, name="port0_addr")
                m.d.comb += addr.eq(Mux(self.load.en, self.load.addr, port.addr))
                wr = mem.write_port()
                m.d.comb += [wr.addr.eq(addr), wr.data.eq(self.load.data), wr.en.eq(self.load.en)]
            m.d.comb += [rd.addr.eq(addr), rd.en.eq(port.en), port.data.eq(rd.data)]
        return m

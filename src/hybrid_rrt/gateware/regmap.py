"""The register map of the AXI4-Lite slave :class:`~.axi.RrtAxiLite` (pure data: the gateware,
the testbenches, the C header, the host's run files and the documentation all come from it).

Layout: the fixed registers from 0x0000; core k's configuration at CFG_BASE + k * CFG_STRIDE
(CFG_BASE = 0x1000); the map window (designs built with ``map_load=True``) at MAP_BASE, a power
of two at or above the configuration's end and the window's size, MAP_WORDS words; the roadmap
window at RM_BASE, the power of two above both, so the slave decodes ``2 * RM_BASE`` bytes.

Register map of the differential drive (other robots have other fields, and
:class:`RegisterMap` gives any design's map; :func:`register_table` is the same map as the
Markdown table of ``docs/zedboard.md`` and each build tree's ``README.md``). The table is made
from :func:`register_map` when the module is imported, so it is the code's map:
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, cast

from amaranth.hdl import ShapeLike

from amaranth import Shape
from amaranth.lib import data

from ..checks import check_int
from ..maps.grid import pow2_ceil
from .core import config_layout
from .records import record_layout

if TYPE_CHECKING:
    from ..model.kinematics import Kinematics

__all__ = [
    "RegisterMap",
    "register_map",
    "register_table",
    "register_list_table",
    "layout_fields",
    "config_words",
    "config_fields",
    "pack_map",
    "ID_VALUE",
    "KINEMATICS_CODES",
    "REGISTERS",
    "CONTROL_BITS",
    "STATUS_BITS",
    "CFG_BASE",
    "MAP_EDGE_MAX",
    "OKAY",
    "SLVERR",
]

#: The largest storage edge MAP_SHAPE can describe (10 bits per axis).
MAP_EDGE_MAX = 512


def layout_fields(layout: ShapeLike, prefix: str = "", offset: int = 0) -> list[dict[str, Any]]:
    """Flat ``[{name, offset, width, signed}]`` of a data layout (arrays as ``name[i]``)."""
    out = []
    if isinstance(layout, data.StructLayout):
        for name, f in layout:
            out += layout_fields(
                f.shape, f"{prefix}{name}" if not prefix else f"{prefix}.{name}", offset + f.offset
            )
    elif isinstance(layout, data.ArrayLayout):
        elem = layout.elem_shape
        size = Shape.cast(elem).width
        for i in range(layout.length):
            out += layout_fields(elem, f"{prefix}[{i}]", offset + i * size)
    else:
        shape = Shape.cast(layout)
        out.append({"name": prefix, "offset": offset, "width": shape.width, "signed": shape.signed})
    return out


#: ``"RRT"`` and the register-map version.
ID_VALUE = 0x52525402
#: INFO[31:24] for each robot.
KINEMATICS_CODES = ("differential", "quadcopter", "fixedwing")
#: Offset of core 0's configuration words.
CFG_BASE = 0x1000
#: AXI responses.
OKAY, SLVERR = 0b00, 0b10

#: Fixed registers: name -> byte offset.
REGISTERS = {
    "ID": 0x000,
    "INFO": 0x004,
    "ARCH": 0x008,
    "DEPTH": 0x00C,
    "CFG_BASE": 0x010,
    "CFG_STRIDE": 0x014,
    "RM_BASE": 0x018,
    "RM_STRIDE": 0x01C,
    "CONTROL": 0x020,
    "STATUS": 0x024,
    "TARGET": 0x028,
    "COUNT": 0x02C,
    "CYCLES_LO": 0x030,
    "CYCLES_HI": 0x034,
    "MAP_BASE": 0x038,
    "MAP_WORDS": 0x03C,
    "MAP_SHAPE": 0x040,
}
#: Bit numbers in CONTROL and STATUS.
CONTROL_BITS = {"START": 0, "SOFT_RESET": 1, "IRQ_EN": 2}
STATUS_BITS = {"BUSY": 0, "DONE": 1, "INCOMPLETE": 2, "IRQ": 3, "REFUSED": 4, "BUS_ERROR": 5}

_REFUSABLE = "RW, refused while busy"

_FIELD_TEXT = {
    "seed": "LFSR seed",
    "goal_bias": "goal bias, in 1/65536",
    "step": "step length",
    "max_turn": "turn bound per step",
    "max_climb": "flight-path change bound per step",
    "max_gamma": "flight-path angle bound",
    "core": "core",
    "index": "node index in its core's tree",
    "parent": "parent's node index",
}
_ARRAY_TEXT = {
    "lo": "sampling region low corner",
    "hi": "sampling region high corner",
    "goal": "goal position",
}


def _field_text(name, width, signed, design_width=False):
    head, _, rest = name.partition(".")
    if head in ("start", "state"):
        what = f"{head} state {rest}" if head == "start" else f"state {rest}"
    elif "[" in head:
        base, axis = head[:-1].split("[")
        what = f"{_ARRAY_TEXT[base]}, axis {axis}"
    else:
        what = _FIELD_TEXT[head]
    kind = "signed" if signed else "unsigned"
    return f"{what} ({kind}, design width)" if design_width else f"{what} ({kind} {width}-bit)"


def _hex(v, digits=4):
    return f"0x{v:0{digits}X}"


class RegisterMap:
    """The address map of an :class:`RrtAxiLite` (pure data: the gateware, the testbench, the
    C header and the documentation all come from it).

    Parameters
    ----------
    kinematics : Kinematics
    n : int
        Cores (1 to 255).
    depth : int
        Roadmap capacity in records (1 to 65536).
    index_bits, core_bits, coord_bits : int
        Widths of the record's index/parent, core and position fields.
    map_shape : tuple of int or None
        The map's block-RAM storage shape ``(x, y[, z])`` (powers of two) when the design has a
        map window (:class:`~.axi.RrtAxiLite` with ``map_load=True``), else None.
    """

    def __init__(
        self,
        kinematics: Kinematics,
        *,
        n: int,
        depth: int,
        index_bits: int,
        core_bits: int,
        coord_bits: int,
        map_shape: Sequence[int] | None = None,
    ) -> None:
        n = check_int(n, "Cores", lo=1, hi=255)
        depth = check_int(depth, "Depth", lo=1, hi=1 << 16)
        index_bits = check_int(index_bits, "Index bits", lo=1)
        core_bits = check_int(core_bits, "Core bits", lo=1)
        coord_bits = check_int(coord_bits, "Coordinate bits", lo=1, hi=32)
        if kinematics.name not in KINEMATICS_CODES:
            raise ValueError(
                f"Kinematics must be one of {', '.join(KINEMATICS_CODES)}, not {kinematics.name!r}"
            )
        self.kinematics = kinematics
        self.n = n
        self.depth = depth
        self.index_bits = index_bits
        self.core_bits = core_bits
        self.coord_bits = coord_bits
        self.config_fields = _with_words(layout_fields(config_layout(kinematics)))
        self.record_fields = _with_words(
            layout_fields(
                record_layout(
                    kinematics, index_bits=index_bits, core_bits=core_bits, coord_bits=coord_bits
                )
            )
        )
        self.cfg_stride = 4 * pow2_ceil(len(self.config_fields))
        self.rm_stride = 4 * pow2_ceil(len(self.record_fields))
        self.window_slots = pow2_ceil(depth)
        cfg_end = CFG_BASE + n * self.cfg_stride
        if map_shape is not None:
            map_shape = tuple(
                check_int(s, "Map storage edge", lo=1, hi=MAP_EDGE_MAX) for s in map_shape
            )
            if len(map_shape) not in (2, 3) or any(s & (s - 1) for s in map_shape):
                raise ValueError(f"Map shape must be 2 or 3 powers of two, not {map_shape!r}")
            cells = 1
            for s in map_shape:
                cells *= s
            self.map_shape: tuple[int, ...] | None = map_shape
            self.map_cells = cells
            self.map_words = -(-cells // 32)
            # aligned to its own size, so a map word's index is the address bits above it
            self.map_base = max(pow2_ceil(cfg_end), pow2_ceil(4 * self.map_words))
            end = self.map_base + 4 * self.map_words
        else:
            self.map_shape = None
            self.map_cells = self.map_words = self.map_base = 0
            end = cfg_end
        self.rm_base = max(pow2_ceil(end), self.window_slots * self.rm_stride)
        #: Byte-address bits the slave decodes (its ``s_axi_awaddr``/``araddr`` width).
        self.addr_bits = self.rm_base.bit_length()

    @property
    def aperture(self):
        """Bytes of address space the slave decodes: ``2 * rm_base``."""
        return 1 << self.addr_bits

    def config_address(self, core, field):
        """Byte offset of ``field`` (a :func:`layout_fields` name) of ``core``'s configuration."""
        core = check_int(core, "Core")
        if not 0 <= core < self.n:
            raise ValueError(f"Core must be from 0 to {self.n - 1}, not {core!r}")
        return CFG_BASE + core * self.cfg_stride + 4 * _word_of(self.config_fields, field)

    def map_address(self, word):
        """Byte offset of map word ``word`` (cells ``32 * word`` to ``32 * word + 31``)."""
        word = check_int(word, "Map word")
        if not 0 <= word < self.map_words:
            if not self.map_words:
                raise ValueError("This design has no map window")
            raise ValueError(f"Map word must be from 0 to {self.map_words - 1}, not {word!r}")
        return self.map_base + 4 * word

    @property
    def map_shape_word(self):
        """MAP_SHAPE's value: the storage shape x [9:0], y [19:10], z [29:20] (z = 1 for a
        2-D map; 0 without a map window)."""
        if self.map_shape is None:
            return 0
        x, y, z = (self.map_shape + (1,))[:3]
        return x | y << 10 | z << 20

    def map_words_of(self, grid):
        """The MAP window's words for ``grid`` (an :class:`~hybrid_rrt.maps.OccupancyGrid` of
        this design's storage shape): bit j of word w is cell ``32 * w + j`` in storage order
        (:meth:`~hybrid_rrt.maps.OccupancyGrid.storage_words`), 1 = blocked."""
        if self.map_shape is None:
            raise ValueError("This design has no map window")
        if tuple(grid.storage_shape) != self.map_shape:
            raise ValueError(
                f"Map {grid.name!r} has storage shape "
                f"{'x'.join(map(str, grid.storage_shape))}; this design's is "
                f"{'x'.join(map(str, self.map_shape))}"
            )
        return pack_map(grid.storage_words())

    def record_address(self, index, field):
        """Byte offset of ``field`` of roadmap record ``index``."""
        index = check_int(index, "Record index")
        if not 0 <= index < self.depth:
            raise ValueError(f"Record index must be from 0 to {self.depth - 1}, not {index!r}")
        return self.rm_base + index * self.rm_stride + 4 * _word_of(self.record_fields, field)

    def rows(self):
        """The register map as rows ``{offset, name, access, reset, description}``."""
        return register_map(self.kinematics)

    def table(self):
        """The register map as a Markdown table."""
        return register_table(self.kinematics)

    def as_dict(self):
        """A JSON-able description (what software needs to drive the slave)."""
        return {
            "kinematics": self.kinematics.name,
            "n": self.n,
            "depth": self.depth,
            "index_bits": self.index_bits,
            "core_bits": self.core_bits,
            "coord_bits": self.coord_bits,
            "registers": dict(REGISTERS),
            "control_bits": dict(CONTROL_BITS),
            "status_bits": dict(STATUS_BITS),
            "id": ID_VALUE,
            "cfg_base": CFG_BASE,
            "cfg_stride": self.cfg_stride,
            "rm_base": self.rm_base,
            "rm_stride": self.rm_stride,
            "addr_bits": self.addr_bits,
            "aperture": self.aperture,
            "map_base": self.map_base,
            "map_words": self.map_words,
            "map_shape": list(self.map_shape) if self.map_shape else None,
            "config_fields": [dict(f) for f in self.config_fields],
            "record_fields": [dict(f) for f in self.record_fields],
        }

    def decode_record(self, words):
        """``(core, index, parent, state)`` from a record's window words (ints, as read)."""
        values = {}
        for f in self.record_fields:
            v = words[f["word"]] & ((1 << f["width"]) - 1)
            if f["signed"] and v >> (f["width"] - 1):
                v -= 1 << f["width"]
            values[f["name"]] = v
        state = tuple(values[f"state.{k}"] for k in self.kinematics.fields)
        return values["core"], values["index"], values["parent"], state

    def config_words(self, value):
        """The register words (ints, 32-bit two's complement) of a ``config_value`` dict."""
        return config_words(self.config_fields, value)


def config_words(fields: Sequence[Mapping[str, Any]], value: Mapping[str, Any]) -> list[int]:
    """The register words of a ``config_value`` dict for ``fields`` (``RegisterMap.config_fields``
    or :func:`config_fields` of a robot), one per field in word order, 32-bit two's complement."""
    flat = _flatten(value)
    return [flat[f["name"]] & 0xFFFFFFFF for f in fields]


def config_fields(kinematics: Kinematics) -> list[dict[str, Any]]:
    """The configuration fields of ``kinematics`` in word order, each with its ``word``."""
    return _with_words(layout_fields(config_layout(kinematics)))


def pack_map(bits: Sequence[int]) -> list[int]:
    """32-bit map-window words of a flat list of cell bits in storage order: bit j of word w is
    cell ``32 * w + j``."""
    words = []
    for w in range(-(-len(bits) // 32)):
        v = 0
        for j, bit in enumerate(bits[32 * w : 32 * w + 32]):
            v |= int(bit) << j
        words.append(v)
    return words


def _with_words(fields):
    return [dict(f, word=j) for j, f in enumerate(fields)]


def _word_of(fields, name):
    for f in fields:
        if f["name"] == name:
            return f["word"]
    raise ValueError(f"No field {name!r}; fields are {', '.join(f['name'] for f in fields)}")


def _flatten(value, prefix=""):
    out = {}
    if isinstance(value, dict):
        for k, v in value.items():
            out.update(_flatten(v, f"{prefix}.{k}" if prefix else k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            out.update(_flatten(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = int(value)
    return out


def register_map(kinematics: Kinematics | str) -> list[dict[str, Any]]:
    """The register map of a slave for ``kinematics`` (an instance or a name) as rows
    ``{offset, name, access, reset, description}``; offsets of the per-core configuration and
    of the window are expressions in ``k`` (core) and ``i`` (record)."""
    if isinstance(kinematics, str):
        from ..model.kinematics import make_kinematics

        kinematics = cast("Kinematics", make_kinematics(kinematics))
    cfg = _with_words(layout_fields(config_layout(kinematics)))
    # the record's field names and words do not depend on the design widths' values
    rec = _with_words(
        layout_fields(record_layout(kinematics, index_bits=1, core_bits=1, coord_bits=1))
    )
    cfg_stride = 4 * pow2_ceil(len(cfg))
    rm_stride = 4 * pow2_ceil(len(rec))
    r = REGISTERS
    rows = [
        (
            r["ID"],
            "ID",
            "R",
            _hex(ID_VALUE, 8),
            '"RRT" (0x525254) and register-map version 2 in bits 7:0',
        ),
        (
            r["INFO"],
            "INFO",
            "R",
            "design",
            "N cores [7:0], configuration words per core [15:8], record words [23:16], "
            "kinematics [31:24] (0 differential, 1 quadcopter, 2 fixedwing)",
        ),
        (
            r["ARCH"],
            "ARCH",
            "R",
            "design",
            "write network [1:0] (0 hierarchical, 1 combinatorial, 2 hybrid), "
            "M combinatorial cores [15:8]",
        ),
        (
            r["DEPTH"],
            "DEPTH",
            "R",
            "design",
            "roadmap capacity in records: window slots 0 to DEPTH - 1",
        ),
        (r["CFG_BASE"], "CFG_BASE", "R", _hex(CFG_BASE), "offset of core 0's configuration"),
        (
            r["CFG_STRIDE"],
            "CFG_STRIDE",
            "R",
            f"0x{cfg_stride:X}",
            "bytes from one core's configuration to the next",
        ),
        (
            r["RM_BASE"],
            "RM_BASE",
            "R",
            "design",
            "offset of the roadmap window (a power of two; the slave decodes 2 * RM_BASE bytes)",
        ),
        (
            r["RM_STRIDE"],
            "RM_STRIDE",
            "R",
            f"0x{rm_stride:X}",
            "bytes from one roadmap record to the next",
        ),
        (
            r["CONTROL"],
            "CONTROL",
            "RW",
            "0x4",
            "bit 0 START (write 1: start a run; reads 0), bit 1 SOFT_RESET (write 1: reset the "
            "accelerator; reads 0), bit 2 IRQ_EN (interrupt enable)",
        ),
        (
            r["STATUS"],
            "STATUS",
            "R/W1C",
            "0x0",
            "bit 0 BUSY, bit 1 DONE, bit 2 INCOMPLETE (every core full before the target), "
            "bit 3 IRQ (pending; write 1 to clear), bit 4 REFUSED (a configuration or map write "
            "while busy; W1C), bit 5 BUS_ERROR (an unmapped or read-only access; W1C)",
        ),
        (
            r["TARGET"],
            "TARGET",
            _REFUSABLE,
            "plan",
            "K: the run ends when the roadmap holds K records [15:0] (K above DEPTH acts as DEPTH)",
        ),
        (r["COUNT"], "COUNT", "R", "0x0", "records in the roadmap (the node counter)"),
        (
            r["CYCLES_LO"],
            "CYCLES_LO",
            "R",
            "0x0",
            "cycle counter bits 31:0 (cycles busy in the last or current run); reading it "
            "latches CYCLES_HI",
        ),
        (
            r["CYCLES_HI"],
            "CYCLES_HI",
            "R",
            "0x0",
            "cycle counter bits 63:32, as latched by the last CYCLES_LO read",
        ),
        (
            r["MAP_BASE"],
            "MAP_BASE",
            "R",
            "design",
            "offset of the map window (0: the design has none; aligned to the window's size)",
        ),
        (
            r["MAP_WORDS"],
            "MAP_WORDS",
            "R",
            "design",
            "32-bit words in the map window (cells / 32; 0: no map window)",
        ),
        (
            r["MAP_SHAPE"],
            "MAP_SHAPE",
            "R",
            "design",
            "map storage shape: x [9:0], y [19:10], z [29:20] (z = 1 for 2-D; 0: no map window)",
        ),
    ]
    out = [
        {"offset": _hex(off), "name": name, "access": acc, "reset": reset, "description": desc}
        for off, name, acc, reset, desc in rows
    ]
    for f in cfg:
        out.append(
            {
                "offset": f"0x{CFG_BASE:X} + 0x{cfg_stride:X}*k + 0x{4 * f['word']:02X}",
                "name": f"CFG[k].{f['name']}",
                "access": _REFUSABLE,
                "reset": "plan",
                "description": "core k: " + _field_text(f["name"], f["width"], f["signed"]),
            }
        )
    out.append(
        {
            "offset": "MAP_BASE + 0x4*w",
            "name": "MAP[w]",
            "access": "W, refused while busy",
            "reset": "plan",
            "description": "map cells 32w to 32w + 31 in storage order x + X*(y + Y*z), bit j "
            "cell 32w + j, 1 blocked; written one cell per cycle (32 cycles), "
            "WSTRB selects the bytes' cells; reads answer SLVERR",
        }
    )
    for f in rec:
        # sized to the design: core and index to N and the capacity, positions to the map
        design_width = f["name"].removeprefix("state.") not in kinematics.angle_fields
        out.append(
            {
                "offset": f"RM_BASE + 0x{rm_stride:X}*i + 0x{4 * f['word']:02X}",
                "name": f"RM[i].{f['name']}",
                "access": "R",
                "reset": "-",
                "description": "roadmap record i: "
                + _field_text(f["name"], f["width"], f["signed"], design_width),
            }
        )
    return out


def register_table(kinematics: Kinematics | str) -> str:
    """:func:`register_map` as a Markdown table (``docs/zedboard.md`` has the differential
    drive's, each build tree's ``README.md`` its design's)."""
    lines = ["| Offset | Name | Access | Reset | Description |", "|---|---|---|---|---|"]
    for row in register_map(kinematics):
        lines.append(
            f"| {row['offset']} | {row['name']} | {row['access']} | {row['reset']} | "
            f"{row['description']} |"
        )
    return "\n".join(lines)


def _rst_text(text):
    """``text`` as reStructuredText: inline markup characters escaped (``_`` only ends a
    reference at the end of a word, and no cell has one there), a lone dash kept."""
    for c in "\\*`|":
        text = text.replace(c, "\\" + c)
    return "\\-" if text == "-" else text


def register_list_table(kinematics: Kinematics | str) -> str:
    """:func:`register_map` as a reStructuredText list table (this module's docstring has the
    differential drive's)."""
    lines = [".. list-table::", "   :header-rows: 1", ""]
    rows = [("Offset", "Name", "Access", "Reset", "Description")]
    keys = ("offset", "name", "access", "reset", "description")
    rows += [tuple(row[k] for k in keys) for row in register_map(kinematics)]
    for row in rows:
        lines.append(f"   * - {_rst_text(row[0])}")
        lines += [f"     - {_rst_text(cell)}" for cell in row[1:]]
    return "\n".join(lines)


__doc__ += "\n" + register_list_table("differential") + "\n"

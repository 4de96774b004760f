"""One Verilog module per distinct design unit, for Verilator builds: :func:`share_modules`.

Amaranth writes one Verilog module per *instance*: the N cores of a system become N copies of
the core's modules (``\\rrt_hybrid.core0.tree``, ``\\rrt_hybrid.core1.tree``, ...) that differ
only in the names of anonymous nets (``\\port$1381$0`` against ``\\port$2591$0``: a global
counter) and in a few per-instance constants (the core's number in its records, its grid's
origin). Verilator compiles every copy: an N = 64 system was 64 times the core's C++, and its
build took 19 to 36 minutes on a 2-core machine. :func:`share_modules` rewrites the text so that
the copies are one module instantiated N times, which Verilator compiles once:

* **Renaming.** In each module the escaped identifiers with a ``$<digit>`` in them (Amaranth's
  and Yosys' anonymous names) are ranked in natural sort order (the counters of two copies
  differ by offsets, so their orders agree); escaped ports become ``\\_pN`` and other nets
  ``\\_sN`` for the comparison. The shared module keeps its first copy's net names; a
  parent's connections to a child name the child's ``\\_pN`` ports and are sorted.
* **Constants lifted to ports.** Copies whose renamed texts differ only in sized literals
  (``4'h9`` against ``4'h8``) in ``assign`` lines or connections become one module with an
  input port ``\\_kJ`` per differing literal; each instance ties its port to its literal.
  A literal of the port's width is the same operand as the port. A narrower one (Amaranth
  writes a constant at its value's width: ``$signed(14'h1d00)`` against ``$signed(16'h6200)``)
  is widened to the widest copy's width only where that cannot change a value: a whole
  connection (zero-extended, as the connection would), or ``assign X = A +/- L;`` with ``L``
  no wider than ``X`` (zero-extended when the expression is unsigned, sign-extended when both
  operands are ``$signed``). Copies that differ in other literals (initial values, ``always``
  blocks) split into groups that agree there.
* **Hierarchical blocks.** A shared module of at least ``min_instances`` instances and
  ``min_chars`` characters gets Verilator's ``hier_block`` metacomment and a plain name;
  ``--hierarchical`` then verilates and compiles it once (without it Verilator inlines each
  instance's logic again). Module names then lose their top's name, so that the same block in
  systems of other names is the same text (and its compile a ccache hit).

Copies are decided children first (by height), so a child's lifted constant is a literal in
its parent's connection and is lifted again, up to the first module with one instance; top
modules (never instantiated) keep their text and ports. Cores whose grids have other box sizes
differ in bit selects, not only in literals, and stay apart: a plan of 64 cores makes a few
core modules. The rewrite is proved equivalent on a test design (tests/test_sim_share.py,
Yosys ``equiv_induct``, with a mutant it rejects); Verilator builds of rewritten systems give
the golden model's roadmaps, and Icarus builds, which stay unrewritten, too.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field

__all__ = ["share_modules", "split_blocks", "ShareError", "HIER_BLOCK"]

HIER_BLOCK = "/*verilator hier_block*/"  # the metacomment :func:`share_modules` marks blocks with


class ShareError(RuntimeError):
    """The text is not in the shape Yosys' ``write_verilog`` gives (the rewrite refuses).

    A :class:`RuntimeError`, not a :class:`ValueError`: the text is the tools' own output, so a
    refusal is an internal failure, which the command line lets through as a traceback instead
    of reporting it as bad input (exit 2)."""


_ANON = re.compile(r"\\\S*\$\d\S*")  # escaped identifiers with a $<digit>: anonymous nets
_ESCAPED = re.compile(r"\\\S+")  # an escaped identifier: up to the next white space
_RENAMED = re.compile(r"\\_s\d+")  # what _ANON names are renamed to
_LITERAL = re.compile(r"\b(\d+)'([hbd])([0-9a-fA-FxzXZ_]+)")
_INSTANCE = re.compile(r"^  (\\\S+ |\w+) (\\\S+ |\w+) ?\(\n(.*?)\n  \);\n", re.S | re.M)
_CONNECTION = re.compile(r"^    \.(\\\S+ |\w+) ?\((.*)\),?$")
_HEADER = re.compile(r"^module (\\\S+ |\w+) ?\((.*?)\);\n", re.S)


def _renamed(rename, mt):
    return rename.get(mt.group(0), mt.group(0))


def _natural(text):
    parts = re.split(r"(\d+)", text)
    return tuple((1, int(p), "") if i % 2 else (0, 0, p) for i, p in enumerate(parts))


@dataclass
class _Module:
    name: str  # as written in a cell type: escaped names keep their trailing space
    attrs: str  # the attribute lines before ``module``
    ports: list[str]  # header port names, as written
    body: str  # everything after the header up to (not including) ``endmodule``
    header: str  # the ``module ...;`` text as written (ANSI headers of wrappers too)
    children: set = field(default_factory=set)


def _split(text):
    """The preamble and the modules of a ``write_verilog`` text."""
    chunks = text.split("endmodule\n")
    if chunks[-1].strip():
        raise ShareError("Verilog text does not end with endmodule")
    preamble, modules = None, []
    for chunk in chunks[:-1]:
        if chunk.startswith("module "):
            at = -1
        else:
            at = chunk.find("\nmodule ")
            if at < 0:
                raise ShareError("a chunk of the Verilog text has no module header")
        head, rest = chunk[: at + 1], chunk[at + 1 :]
        lines = head.split("\n")
        attr_start = len(lines) - 1
        while attr_start > 0 and lines[attr_start - 1].startswith("(*"):
            attr_start -= 1
        prefix, attrs = "\n".join(lines[:attr_start]), "\n".join(lines[attr_start:])
        if preamble is None:
            preamble = prefix + ("\n" if prefix else "")
        elif prefix.strip():
            raise ShareError("text between modules that is not an attribute")
        mt = _HEADER.match(rest)
        if not mt:
            raise ShareError(f"unparsed module header: {rest[:80]!r}")
        name = mt.group(1)
        ports = [p.strip() for p in mt.group(2).replace("\n", " ").split(",") if p.strip()]
        modules.append(_Module(name, attrs, ports, rest[mt.end() :], mt.group(0)))
    return preamble or "", modules


def _key(name):
    return name.strip()


def _levels(modules):
    """The modules by height (leaves first): copies of a module have the same height, so every
    copy of a child is decided on before any parent is rewritten."""
    by_name = {_key(m.name): m for m in modules}
    for m in modules:
        for mt in _INSTANCE.finditer(m.body):
            if _key(mt.group(1)) in by_name:
                m.children.add(_key(mt.group(1)))
    height: dict[str, int] = {}

    def visit(name, stack=()):
        if name in height:
            return height[name]
        if name in stack:
            raise ShareError(f"module {name} instantiates itself")
        h = 1 + max((visit(c, (*stack, name)) for c in by_name[name].children), default=-1)
        height[name] = h
        return h

    levels: dict[int, list] = {}
    for m in modules:
        levels.setdefault(visit(_key(m.name)), []).append(m)
    return [levels[h] for h in sorted(levels)]


def share_modules(
    text: str, *, hier_blocks: bool = True, min_instances: int = 4, min_chars: int = 20_000
) -> str:
    """``text`` (Yosys ``write_verilog`` output) with the copies of each module made one module;
    see the module docstring. ``hier_blocks``: a shared module with at least ``min_instances``
    instances and ``min_chars`` characters gets Verilator's ``hier_block`` metacomment, so that
    a Verilator run with ``--hierarchical`` compiles it once (without it Verilator inlines each
    instance's logic again). A block costs its own Verilator run and compile: an N = 4 system
    whose cores make two modules of two instances built in 45 s as blocks, 31.5 s without.
    Raises :class:`ShareError` on text it cannot parse."""
    preamble, modules = _split(text)
    if any(re.search(r"\\_[spk]\d", m.body) for m in modules):
        raise ShareError("the text already has \\_sN, \\_pN or \\_kN names")
    levels = _levels(modules)
    parents = {c for m in modules for c in m.children}
    # original module -> (the module its instances now use, {its port: that module's port},
    # [(lifted port, this module's literal)])
    uses: dict[str, tuple[str, dict, list]] = {}

    def rewrite_instance(mt):
        typ, inst, conns = mt.group(1), mt.group(2), mt.group(3)
        if _key(typ) not in uses:
            return mt.group(0)
        target, pmap, extra = uses[_key(typ)]
        lines = []
        for line in conns.split("\n"):
            c = _CONNECTION.match(line)
            if not c:
                raise ShareError(f"unparsed connection: {line!r}")
            port = c.group(1).strip()
            lines.append(f"    .{pmap.get(port, port)} ({c.group(2)})")
        lines += [f"    .{port} ({lit})" for port, lit in extra]
        lines.sort()
        return f"  {target} {inst.strip()} (\n" + ",\n".join(lines) + "\n  );\n"

    texts = {}
    for level in levels:
        groups: dict[str, list] = {}
        for m in level:
            body = _INSTANCE.sub(rewrite_instance, m.body)
            if _key(m.name) not in parents:  # a top module: kept as it is
                texts[_key(m.name)] = _emit(m, m.ports, body, [])
                continue
            own = set(m.ports)
            escaped_ports = {p for p in m.ports if p.startswith("\\")}
            names = sorted(
                set(_ANON.findall(" ".join(m.ports) + "\n" + body)) | escaped_ports, key=_natural
            )
            # escaped ports become \_pN (Verilator writes a hierarchical block's ports
            # unescaped: \config would be the keyword), kept in the shared module, so a
            # parent's connections to any copy name the same ports; other anonymous nets
            # become \_sN, given back the first copy's names in the shared module
            rename = {n: f"\\_{'p' if n in own else 's'}{i}" for i, n in enumerate(names)}
            canon = _ESCAPED.sub(functools.partial(_renamed, rename), body)
            ports = [rename.get(p, p) for p in m.ports]
            skeleton = _LITERAL.sub(lambda mt: f"?'{mt.group(2)}?", canon)
            key = "\n".join([m.attrs, " ".join(ports), skeleton])
            groups.setdefault(key, []).append((m, body, canon, rename))
        for members in groups.values():
            _share(members, uses, texts)
    kept = [texts[_key(m.name)] for m in modules if _key(m.name) in texts]
    if hier_blocks:
        kept = _mark_hier_blocks(kept, min_instances, min_chars)
    return preamble + "".join(kept)


def split_blocks(text: str) -> tuple[str, list[str]]:
    """``text`` (:func:`share_modules`' output) as the text outside its hierarchical blocks and
    one text per block: the block's module and the modules only it instantiates, in the order
    of ``text``. Joined, they are ``text``'s modules.

    Verilator writes each block's C++ with the file name and line of its Verilog in it: a block
    in its own file, named by its content (:func:`hybrid_rrt.sim.cache.build`), compiles to the
    same C++ in every system that has it, so ccache compiles it once for all of them."""
    preamble, modules = _split(text)
    _levels(modules)  # each module's children
    by_name = {_key(m.name): m for m in modules}
    parents: dict[str, set] = {name: set() for name in by_name}
    for m in modules:
        for child in m.children:
            parents[child].add(_key(m.name))
    owners: dict[str, frozenset] = {}

    def owner(name):
        # the blocks (or None: the main text) whose subtree a module is in
        if name not in owners:
            if HIER_BLOCK in by_name[name].body:
                owners[name] = frozenset([name])
            elif not parents[name]:
                owners[name] = frozenset([None])
            else:
                owners[name] = frozenset().union(*(owner(p) for p in parents[name]))
        return owners[name]

    main: list[str] = []
    blocks: dict[str, list[str]] = {}
    for m in modules:
        who = owner(_key(m.name))
        piece = _emit(m, m.ports, m.body, [])
        if len(who) == 1 and None not in who:
            blocks.setdefault(next(iter(who)), []).append(piece)
        else:
            main.append(piece)
    return preamble + "".join(main), ["".join(b) for b in blocks.values()]


def _mark_hier_blocks(texts, min_instances, min_chars):
    """Modules with at least ``min_instances`` instances and ``min_chars`` characters become
    Verilator hierarchical blocks, under a plain name (Verilator's hierarchical flow does not
    find a block by an escaped name such as ``\\rrt_hybrid.core0``: it inlines it again).

    No module name keeps its top's name: ``\\rrt_hybrid.core0`` becomes the block
    ``core0_shared`` and ``\\rrt_hybrid.core0.search`` becomes ``\\core0.search``. So a block
    (its own Verilator run and compile) is the same text, and its C++ the same files, in every
    system that has the same core: with each block in a file of its own (:func:`split_blocks`),
    the hierarchical, combinatorial and hybrid systems of a cell compile their cores once
    between them through ccache."""
    cells: dict[str, int] = {}
    for text in texts:
        for mt in _INSTANCE.finditer(text):
            cells[_key(mt.group(1))] = cells.get(_key(mt.group(1)), 0) + 1
    taken = {_name_of(text) for text in texts}
    renames, blocks = {}, set()
    for text in texts:
        name = _name_of(text)
        tail = name.lstrip("\\").split(".", 1)[-1]
        if cells.get(name, 0) >= min_instances and len(text) >= min_chars:
            plain = re.sub(r"\W", "_", tail) + "_shared"
            while plain in taken:
                plain += "_"
            blocks.add(name)
        elif name.startswith("\\") and "." in name and f"\\{tail}" not in taken:
            plain = f"\\{tail} "  # still escaped: a space ends the name
        else:
            continue
        taken.add(plain.strip())
        renames[name] = plain
    out = []
    for text in texts:
        name = _name_of(text)
        if name in renames:
            if name in blocks:
                at = text.index(");\n", re.search(r"^module ", text, re.M).start()) + 3
                text = f"{text[:at]}  {HIER_BLOCK}\n{text[at:]}"
            header = f"module {renames[name].strip()} ("
            text = re.sub(
                rf"^module {re.escape(name)} ?\(",
                header.replace("\\", "\\\\"),  # an escaped name's backslash is no group
                text,
                count=1,
                flags=re.M,
            )
        text = _INSTANCE.sub(
            lambda mt: (
                f"  {renames[_key(mt.group(1))]} {mt.group(0)[len(mt.group(1)) + 3 :]}"
                if _key(mt.group(1)) in renames
                else mt.group(0)
            ),
            text,
        )
        out.append(text)
    return out


def _name_of(text):
    return _key(re.search(r"^module (\\\S+ |\w+)", text, re.M).group(1))


def _share(members, uses, texts):
    """Decide on one group of modules whose renamed texts differ at most in literals."""
    first, _, canon0, rename0 = members[0]
    back = {v: k for k, v in rename0.items()}  # nets keep the first copy's names
    lits = [list(_LITERAL.finditer(canon)) for _, _, canon, _ in members]
    differ = [j for j in range(len(lits[0])) if len({ls[j].group(0) for ls in lits}) > 1]
    # a differing literal where no port may stand (an initial value, a literal in an always
    # block) must be the same in all copies of a shared module: the group splits by them
    fixed = [j for j in differ if not _may_lift(canon0, lits[0][j])]
    if fixed:
        parts: dict[tuple, list] = {}
        for member, ls in zip(members, lits):
            parts.setdefault(tuple(ls[j].group(0) for j in fixed), []).append(member)
        for part in parts.values():
            _share(part, uses, texts)
        return
    lifted = []  # (port, width, how each member's literal is extended to it)
    for i, j in enumerate(differ):
        width = max(int(ls[j].group(1)) for ls in lits)
        ways = {_extension(canon, ls[j], width) for ls, (_, _, canon, _) in zip(lits, members)}
        if len(ways) > 1:
            ways.discard("same")  # the widest copies keep theirs
        if None in ways or len(ways) != 1:
            # a differing literal where a port cannot stand: every module stays its own
            for m, body, _, _ in members:
                texts[_key(m.name)] = _emit(m, m.ports, body, [])
                uses[_key(m.name)] = (m.name, {}, [])
            return
        lifted.append((f"\\_k{i}", width, ways.pop()))
    pieces, at = [], 0
    for (port, _, _), j in zip(lifted, differ):
        mt = lits[0][j]
        pieces += [canon0[at : mt.start()], f"{port} "]
        at = mt.end()
    pieces.append(canon0[at:])
    shared = _RENAMED.sub(lambda mt: back[mt.group(0)], "".join(pieces))
    ports = [rename0.get(p, p) for p in first.ports]
    texts[_key(first.name)] = _emit(first, ports, shared, [(p, w) for p, w, _ in lifted])
    for (m, _, _, rename), ls in zip(members, lits):
        pmap = {p: rename.get(p, p) for p in m.ports}
        ties = [(port, _widened(ls[j], w, way)) for (port, w, way), j in zip(lifted, differ)]
        uses[_key(m.name)] = (first.name, pmap, ties)


_NAME = r"(?:\\\S+ |\w+)"
_SELECT = r"(?:\[\d+(?::\d+)?\])?"
# ``assign X = A + L;`` (or -), L a literal, bare or in $signed(): one Yosys cell per line
_ARITH = re.compile(
    rf"^  assign (?P<lhs>{_NAME})(?P<sel>{_SELECT}) = (?P<a>\$signed\({_NAME}{_SELECT}\)|"
    rf"{_NAME}{_SELECT}) [-+] (?P<b>\$signed\(|)LIT\)?;$"
)


def _width_of(canon, name, select):
    """The width of ``name`` (with its bit ``select``), from its declaration in ``canon``."""
    if select:
        hi, _, lo = select[1:-1].partition(":")
        return int(hi) - int(lo or hi) + 1
    decl = re.search(
        rf"^  (?:wire|reg|input|output)(?: signed)?(?: \[(\d+):(\d+)\])? {re.escape(name)};$",
        canon,
        re.M,
    )
    if not decl:
        return None
    return int(decl.group(1)) - int(decl.group(2)) + 1 if decl.group(1) else 1


def _extension(canon, mt, width):
    """How the literal ``mt`` of ``canon`` may become a ``width``-bit port, or None if it may
    not: ``"same"`` (its own width), ``"zero"`` or ``"sign"`` (widened that way: the value of
    the line it is in does not change)."""
    if not _may_lift(canon, mt):
        return None
    line = _line(canon, mt)
    in_connection = line.startswith("    .")
    if int(mt.group(1)) == width:
        return "same"
    if in_connection:
        # a literal that is a whole connection is assigned to the port: zero-extended there
        return (
            "zero"
            if re.fullmatch(r"    \.\S+ ?\(" + re.escape(mt.group(0)) + r"\),?", line)
            else None
        )
    arith = _ARITH.match(line.replace(mt.group(0), "LIT", 1))
    if not arith or line.count(mt.group(0)) != 1:
        return None
    lhs = _width_of(canon, arith.group("lhs"), arith.group("sel"))
    if lhs is None or width > lhs:
        return None  # the wider literal could widen the expression: not the same value
    signed = bool(arith.group("b"))
    if signed != arith.group("a").startswith("$signed("):
        return None  # a mixed expression is unsigned: no sign extension for the literal
    return "sign" if signed else "zero"


def _line(canon, mt):
    start = canon.rfind("\n", 0, mt.start()) + 1
    end = canon.find("\n", mt.end())
    return canon[start : end if end >= 0 else len(canon)]


def _may_lift(canon, mt):
    """Whether a port may stand for the literal ``mt``: in an ``assign`` line or in a
    connection list (not in a declaration's initial value, an always block, ...)."""
    if _line(canon, mt).startswith("  assign "):
        return True
    return any(a <= mt.start() < b for a, b in _connections(canon))


def _widened(mt, width, way):
    """The literal ``mt`` as a ``width``-bit literal, extended the ``way`` given."""
    w, radix, digits = int(mt.group(1)), mt.group(2), mt.group(3).replace("_", "")
    if way == "same":
        return mt.group(0)
    if any(c in "xzXZ" for c in digits):
        raise ShareError(f"cannot widen {mt.group(0)}")
    value = int(digits, {"h": 16, "b": 2, "d": 10}[radix])
    if way == "sign" and value >> (w - 1) & 1:
        value -= 1 << w
    return f"{width}'h{value & ((1 << width) - 1):x}"


@functools.lru_cache(maxsize=8)
def _connections(canon):
    """The spans of the instance connection lists of ``canon`` (found once per module text:
    :func:`_may_lift` asks for every differing literal)."""
    return [(mt.start(3), mt.end(3)) for mt in _INSTANCE.finditer(canon)]


def _emit(m, ports, body, lifted):
    """A module's text; escaped names are ended by a space, as Verilog needs. A module whose
    ports stay as they were keeps its header as written."""
    attrs = m.attrs.strip() + "\n" if m.attrs.strip() else ""
    if list(ports) == m.ports and not lifted:
        return f"{attrs}{m.header}{body}endmodule\n"
    decls = "".join(f"  input [{w - 1}:0] {p} ;\n" for p, w in lifted)
    names = ", ".join(
        p + " " if p.startswith("\\") else p for p in [*ports, *(p for p, _ in lifted)]
    )
    return f"{attrs}module {m.name.strip()} ({names});\n{decls}{body}endmodule\n"

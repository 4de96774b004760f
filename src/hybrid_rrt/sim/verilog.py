"""Verilog for the simulators: the Icarus time-0 fix and memory initialisers as data files.

* :func:`fix_time0` (Icarus only): Amaranth kicks every ``always @*`` block at time 0 through a
  register declared ``reg \\$auto$verilog_backend...dump_module$N = 0;``. Under Icarus' ``-g2012``
  (what cocotb uses) a declaration initialiser creates no event, so combinational outputs stay X
  until some input changes (amaranth issue 1629). The fix turns the initialiser into
  ``initial #0 ... = 1'b0;`` after an X declaration: the ``#0`` puts the assignment after every
  ``always`` block has reached its event control, so the X -> 0 change wakes them all. (Verilator
  evaluates all logic at time 0 by itself and refuses ``#0`` without ``--timing``, so it gets the
  Verilog unchanged.)
* :func:`compact_inits`: memory initialisers become ``$readmemh`` files.
* :func:`emit_verilog` (from :mod:`hybrid_rrt.verilog`, shared with :mod:`hybrid_rrt.synth`)
  converts an Amaranth component.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from ..verilog import emit_verilog

__all__ = ["emit_verilog", "fix_time0", "compact_inits"]

_KICK = re.compile(
    r"^(\s*)reg (\\\$auto\$verilog_backend\.cc:\d+:dump_module\$\d+)\s+= 0;$", re.MULTILINE
)


def fix_time0(text: str) -> str:
    """Rewrite Amaranth's time-0 kick registers so Icarus (-g2012) evaluates ``always @*`` at 0."""
    return _KICK.sub(r"\1reg \2 ;\n\1initial #0 \2 = 1'b0;", text)


_INIT_BLOCK = re.compile(
    r"^(?P<indent>[ \t]*)initial begin\n(?P<body>(?:[ \t]*(?:\\\S+ |[A-Za-z_][\w$]*)"
    r"\[\d+\] = \d+'h[0-9a-fA-F]+;\n)+)[ \t]*end\n",
    re.MULTILINE,
)
_INIT_LINE = re.compile(
    r"^[ \t]*(\\\S+ |[A-Za-z_][\w$]*)\[(\d+)\] = \d+'h([0-9a-fA-F]+);$", re.MULTILINE
)


def compact_inits(text: str, directory: str | os.PathLike) -> str:
    """Replace each memory's inline ``initial`` block by ``$readmemh`` of a data file.

    Amaranth writes one assignment per word (a map copy is 16,384 lines), which makes the
    simulators' compile time grow with every memory; both read hex files at time 0 instead.
    Files are named by content, so identical memories (the map copies) share one.
    """
    directory = Path(directory)

    def repl(mt):
        words = _INIT_LINE.findall(mt.group("body"))
        name = words[0][0]
        if any(w[0] != name for w in words) or [int(w[1]) for w in words] != list(
            range(len(words))
        ):
            return mt.group(0)  # not a plain 0..N-1 initialiser: keep it
        data = "\n".join(w[2] for w in words) + "\n"
        digest = hashlib.sha1(data.encode()).hexdigest()[:16]
        path = directory / f"init_{digest}.hex"
        if not path.exists():
            path.write_text(data)
        return f'{mt.group("indent")}initial $readmemh("{path}", {name});\n'

    return _INIT_BLOCK.sub(repl, text)

"""Switching activity measured in simulation: :func:`activity_from_vcd`.

:func:`activity_from_vcd` measures the mean toggle rate (transitions per bit per clock cycle,
Vivado's definition: 0.125 = one transition every 8 cycles) of all signals of a VCD (Verilator's
``simulate --waves``); pass it to :func:`~.estimate.estimate_power` as ``toggle_rate``. The
coefficients assume Vivado's propagated vector-less activity corresponds to 12.5 %; a measured
rate rescales the activity-dependent classes.
"""

from __future__ import annotations

import io
import os
from typing import cast

__all__ = ["activity_from_vcd"]


def _find_clock(vars_, clock):
    """The identifier code of the clock variable (see :func:`activity_from_vcd`)."""
    if clock is not None:
        want = str(clock)
        hits = [
            ident
            for ident, (size, names) in vars_.items()
            if any(n == want or n.rsplit(".", 1)[-1] == want for n in names)
        ]
        if not hits:
            raise ValueError(f"No variable named {want!r} in the VCD")
        if len(hits) > 1:
            raise ValueError(
                f"{len(hits)} variables are named {want!r} in the VCD; give the full dotted name"
            )
        if vars_[hits[0]][0] != 1:
            raise ValueError(
                f"Clock {want!r} must be a 1-bit variable, not {vars_[hits[0]][0]} bits"
            )
        return hits[0]
    for exact in (True, False):
        hits = [
            ident
            for ident, (size, names) in vars_.items()
            if size == 1
            and any(
                (n.rsplit(".", 1)[-1].lower() == "clk")
                if exact
                else n.rsplit(".", 1)[-1].lower().endswith("clk")
                for n in names
            )
        ]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise ValueError(f"{len(hits)} candidate clocks in the VCD; name one with clock=")
    raise ValueError(
        "No clock found in the VCD (no 1-bit variable named clk or *clk); name it with clock="
    )


#: Verilator 5's ``$rootio`` scope (after :class:`_VcdStream`), which repeats the top module's
#: ports under their own identifier codes.
_VERILATOR_ROOTIO = "_rootio"


class _VcdStream:
    """A VCD file for pyvcd's tokenizer, with ``$`` in scope and variable names replaced by
    ``_``: Verilator 5 writes a ``$rootio`` scope and Amaranth names like
    ``$auto$verilog_backend...``, which pyvcd rejects as identifiers. Only the header (up to
    ``$enddefinitions``) is rewritten; the value changes are passed through as read."""

    def __init__(self, raw):
        self._raw = raw
        head = bytearray()
        while b"$enddefinitions" not in head:
            line = raw.readline()
            if not line:
                break
            head += line
        out, expect = [], None  # expect: how many tokens until the name to fix
        for tok in bytes(head).split():
            if expect is not None:
                if expect == 0:
                    tok = tok.replace(b"$", b"_")
                    expect = None
                else:
                    expect -= 1
            elif tok == b"$scope":
                expect = 1  # $scope TYPE NAME
            elif tok == b"$var":
                expect = 3  # $var TYPE SIZE ID NAME
            out.append(tok)
        self._head = memoryview(b" ".join(out) + b"\n")
        self._pos = 0

    def readinto(self, buf):
        if self._pos < len(self._head):
            n = min(len(buf), len(self._head) - self._pos)
            buf[:n] = self._head[self._pos : self._pos + n]
            self._pos += n
            return n
        return self._raw.readinto(buf)


def activity_from_vcd(path: str | os.PathLike, clock: str | None = None) -> dict:
    """Mean toggle rate per clock cycle of all signals of the VCD file ``path``.

    Every bit of every variable counts as one signal (aliases, variables sharing an identifier
    code, count once); a transition is a bit changing between 0 and 1 (changes to or from x/z
    are not counted). ``clock`` names the clock variable (its last name component, e.g.
    ``"clk"``, or a full dotted name); by default the one 1-bit variable called ``clk``
    (else the one ending in ``clk``). The clock is left out of the signals. Cycles are the
    clock's 0-to-1 edges. Parsed with pyvcd's ``vcd.reader.tokenize``; Verilator's
    ``$rootio`` scope (a second copy of the top's ports) is left out, so each port counts once.

    Returns a dict: ``toggle_rate`` (toggles / (bits x cycles)), ``toggles``, ``bits``,
    ``signals`` (variables), ``cycles``, ``clock`` (its name).
    """
    from vcd.reader import TokenKind, tokenize

    if not isinstance(path, (str, os.PathLike)) or not os.path.isfile(path):
        raise ValueError(f"No VCD file at {path!r}")
    vars_: dict[str, tuple[int, list[str]]] = {}  # id_code -> (size, [dotted names])
    scope = []
    values: dict[str, str] = {}  # id_code -> bits as a str, MSB first
    toggles: dict[str, int] = {}
    clock_id = None
    cycles = 0
    try:
        with open(path, "rb") as raw:
            f = _VcdStream(raw)
            # pyvcd reads the stream through read/readinto only, which _VcdStream has
            for tok in tokenize(cast(io.BufferedIOBase, f)):
                kind = tok.kind
                if kind is TokenKind.SCOPE:
                    scope.append(tok.scope.ident)
                elif kind is TokenKind.UPSCOPE:
                    if scope:
                        scope.pop()
                elif kind is TokenKind.VAR:
                    v = tok.var
                    if scope[:1] == [_VERILATOR_ROOTIO]:
                        continue  # Verilator's copy of the top's ports: counted once
                    name = ".".join(scope + [v.reference])
                    if v.id_code in vars_:
                        vars_[v.id_code][1].append(name)
                    else:
                        vars_[v.id_code] = (v.size or 1, [name])
                elif kind is TokenKind.ENDDEFINITIONS:
                    clock_id = _find_clock(vars_, clock)
                elif kind is TokenKind.CHANGE_SCALAR or kind is TokenKind.CHANGE_VECTOR:
                    change = (
                        tok.scalar_change if kind is TokenKind.CHANGE_SCALAR else tok.vector_change
                    )
                    ident = change.id_code
                    if ident not in vars_:
                        continue
                    size = vars_[ident][0]
                    new = _bits(change.value, size)
                    old = values.get(ident)
                    values[ident] = new
                    if ident == clock_id:
                        if old == "0" and new == "1":
                            cycles += 1
                        continue
                    n = toggles.get(ident, 0)
                    if old is not None:
                        n += sum(1 for a, b in zip(old, new) if a != b and a in "01" and b in "01")
                    toggles[ident] = n
    except ValueError:
        raise
    except Exception as exc:  # pyvcd's own parse errors
        raise ValueError(f"{os.fspath(path)}: not a readable VCD file ({exc})") from None
    if clock_id is None:
        raise ValueError(f"{os.fspath(path)}: not a VCD file (no $enddefinitions)")
    if cycles == 0:
        raise ValueError(f"{os.fspath(path)}: the clock {vars_[clock_id][1][0]!r} never rises")
    data = {ident: sv for ident, sv in vars_.items() if ident != clock_id}
    bits = sum(size for size, _ in data.values())
    if bits == 0:
        raise ValueError(f"{os.fspath(path)}: no signals besides the clock")
    total = sum(toggles.values())
    return {
        "toggle_rate": total / (bits * cycles),
        "toggles": total,
        "bits": bits,
        "signals": len(data),
        "cycles": cycles,
        "clock": vars_[clock_id][1][0],
    }


def _bits(value, size):
    """A VCD value as ``size`` characters of 0/1/x/z, MSB first (VCD left-extension)."""
    if isinstance(value, int) and not isinstance(value, bool):
        text = format(value, "b")
    else:
        text = str(value).lower()
    if not text:
        text = "x"
    if len(text) < size:
        text = (text[0] if text[0] in "xz" else "0") * (size - len(text)) + text
    return text[-size:]

"""Elaboratables that are meant to stay unelaborated.

A design is sometimes constructed only to be measured or checked: a system whose cores are
synthesised one block at a time, a component whose Verilog is already cached, an accelerator
built to check that an address fits its register aperture. Amaranth warns
``UnusedElaboratable`` for every such object when it is collected; :func:`mark_used` switches
that warning off for an object and for every elaboratable it holds.
"""

from __future__ import annotations

from amaranth._unused import MustUse

__all__ = ["mark_used"]


def mark_used(root: object) -> None:
    """Mark ``root`` and every elaboratable reachable from it (attributes, lists, tuples,
    sets, dict values) as meant to stay unelaborated (Amaranth's per-object switch)."""
    seen: set[int] = set()
    todo = [root]
    while todo:
        obj = todo.pop()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        if isinstance(obj, (list, tuple, set, frozenset)):
            todo.extend(obj)
        elif isinstance(obj, dict):
            todo.extend(obj.values())
        elif isinstance(obj, MustUse):
            obj._MustUse__silence = True
            todo.extend(vars(obj).values())

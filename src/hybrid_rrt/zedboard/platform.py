"""The ZedBoard platform for the build tree: ``boards/zedboard.py``, shipped as
:mod:`hybrid_rrt.boards`.

``boards/`` lives at the repository root, beside ``src/`` (the design card: its pins must not be
copied anywhere else), and ``pyproject.toml`` maps it into the distribution as the subpackage
``hybrid_rrt.boards`` (``package-dir``), so a wheel install and an editable one import the same
file the same way, from any directory. :func:`zedboard_platform_class` returns its
``ZedBoardPlatform``.

:func:`ps_platform` subclasses it for tops whose Zynq PS pins (DDR, FIXED_IO) are top-level
ports without a package pin: the ``processing_system7`` IP constrains those itself, so they are
left out of the XDC.
"""

__all__ = ["zedboard_platform_class", "ps_platform"]

_cache: dict[str, type] = {}


def zedboard_platform_class():
    """``ZedBoardPlatform`` of ``boards/zedboard.py`` (the installed :mod:`hybrid_rrt.boards`)."""
    from ..boards import ZedBoardPlatform

    return ZedBoardPlatform


def ps_platform(vadj="1.8"):
    """A ZedBoard platform instance whose XDC skips ports that come from no resource (the
    PS's DDR and FIXED_IO pins of the block design)."""
    base = zedboard_platform_class()
    if "ps_class" not in _cache:

        class ZedBoardPsPlatform(base):
            """:class:`ZedBoardPlatform` for a top with Zynq PS ports (no package pins here)."""

            def iter_port_constraints_bits(self):
                for name, port, _dir in self._design.ports:
                    metas = port.metadata
                    if all(meta is None for meta in metas):
                        continue  # a PS pin: the PS7 IP places it
                    if len(port) == 1:
                        yield name, metas[0].name, metas[0].attrs
                    else:
                        for bit, meta in enumerate(metas):
                            yield f"{name}[{bit}]", meta.name, meta.attrs

        _cache["ps_class"] = ZedBoardPsPlatform
    return _cache["ps_class"](vadj=vadj)

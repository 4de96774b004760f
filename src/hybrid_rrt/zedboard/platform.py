"""The ZedBoard platform for the build tree: ``boards/zedboard.py``, found from the package.

``boards/`` lives at the repository root, beside ``src/`` (it is not part of the installed
``hybrid_rrt`` package), and its pins must not be copied anywhere else. The build command works
from any directory after ``pip install -e .`` because an editable install keeps this package in
the checkout: :func:`zedboard_platform_class` loads ``<repository>/boards/zedboard.py`` by path
(or reuses ``boards.zedboard`` when it is already imported from that file, as in the tests).
A wheel install has no ``boards/``; then a clear error says so.

:func:`ps_platform` subclasses it for tops whose Zynq PS pins (DDR, FIXED_IO) are top-level
ports without a package pin: the ``processing_system7`` IP constrains those itself, so they are
left out of the XDC.
"""

import importlib.util
import sys
from pathlib import Path

__all__ = ["REPOSITORY", "BOARD_FILE", "zedboard_platform_class", "ps_platform"]

#: The checkout this package lives in (``src/hybrid_rrt/zedboard/`` is three levels down).
REPOSITORY = Path(__file__).resolve().parents[3]
#: Digilent's ZedBoard pins, as an Amaranth platform.
BOARD_FILE = REPOSITORY / "boards" / "zedboard.py"

_cache = {}


def zedboard_platform_class():
    """``ZedBoardPlatform`` from ``boards/zedboard.py`` of this checkout."""
    if "class" in _cache:
        return _cache["class"]
    loaded = sys.modules.get("boards.zedboard")
    if loaded is not None and Path(getattr(loaded, "__file__", "")).resolve() == BOARD_FILE:
        module = loaded
    else:
        if not BOARD_FILE.is_file():
            raise ValueError(f"The ZedBoard platform {BOARD_FILE} is missing: the Zedboard "
                             f"build needs the repository checkout (pip install -e .)")
        spec = importlib.util.spec_from_file_location("hybrid_rrt.zedboard._board",
                                                      BOARD_FILE)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    _cache["class"] = module.ZedBoardPlatform
    return _cache["class"]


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
                        continue                # a PS pin: the PS7 IP places it
                    if len(port) == 1:
                        yield name, metas[0].name, metas[0].attrs
                    else:
                        for bit, meta in enumerate(metas):
                            yield f"{name}[{bit}]", meta.name, meta.attrs
        _cache["ps_class"] = ZedBoardPsPlatform
    return _cache["ps_class"](vadj=vadj)

"""The ZedBoard build: a Vivado build tree for the Zynq-7020 of Digilent's ZedBoard.

:func:`write_tree` (``hybrid-rrt build zedboard --out DIR``) writes, without Vivado:

* ``rrt_axi.v``: the accelerator, :class:`~hybrid_rrt.gateware.axi.RrtAxiLite` (the RRT system
  behind an AXI4-Lite slave; register map in :mod:`hybrid_rrt.gateware.axi`);
* ``zedboard_top.v`` and ``zedboard_top.xdc``: the top level (:mod:`.top`), built with the
  Amaranth platform of ``boards/zedboard.py`` (:mod:`.platform`), so its pins and the GCLK
  clock constraint come from that file;
* ``system_bd.tcl`` and ``build.tcl``: the Zynq PS block design and the project for
  xc7z020clg484-1 (:mod:`.vivado`), and ``build.sh``;
* ``rrt_axi.h``, ``rrt_axi.json``, ``README.md``: for software on the PS;
* ``rrt_driver.h``, ``rrt_driver.c``, ``rrt_example.c``: a bare-metal C driver and example for
  the Cortex-A9 (configure, start, wait for the interrupt, read the cycles and the roadmap;
  :mod:`.software`), which ``tests/test_zedboard_software.py`` compiles with
  ``arm-none-eabi-gcc`` and runs, compiled for the host, against the simulated slave.

The repository's ``hdl/zedboard/`` is this tree for :func:`default_design`.
"""

from .tree import (
    DEFAULT_BASE_ADDRESS,
    DEFAULT_M,
    DEFAULT_SCENARIO,
    RESOURCES_FILE,
    TREE_FILES,
    VivadoMissing,
    ZedboardDesign,
    build_files,
    check_vivado,
    default_design,
    run_vivado,
    write_files,
    write_tree,
)

__all__ = [
    "ZedboardDesign",
    "default_design",
    "build_files",
    "write_tree",
    "write_files",
    "check_vivado",
    "run_vivado",
    "VivadoMissing",
    "DEFAULT_BASE_ADDRESS",
    "DEFAULT_M",
    "DEFAULT_SCENARIO",
    "TREE_FILES",
    "RESOURCES_FILE",
]

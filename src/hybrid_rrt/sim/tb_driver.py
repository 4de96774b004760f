"""cocotb testbench of the build tree's C driver and example (``rrt_driver.c``,
``rrt_example.c``) running against the tree's own accelerator (``rrt_axi.v``).

How the C drives the simulated slave
------------------------------------
:func:`build_host_library` compiles the tree's driver and example, unchanged, for the host
(``gcc -shared -fPIC``) with :data:`HOST_ACCESS_H` forced in first (``-include``): it defines
``RRT_USER_ACCESS``, so ``rrt_read32``/``rrt_write32``/``rrt_access_error`` are the functions of
:data:`HOST_ACCESS_C`, which call function pointers set by its C ``rrt_host_connect``, and
``RRT_POLL_HOOK`` calls a third one between two polls of STATUS. Nothing else in the C changes:
the example's ``main`` is the bare-metal one.

In the cocotb test the library is loaded with ctypes and the C function (``main``, or one
driver function) runs in a thread started by :func:`cocotb.task.bridge`, so the simulation
waits while the C computes. Each register access of the C calls a ctypes callback in that thread,
which calls a :func:`cocotb.task.resume` wrapper of an ``async`` cocotbext-axi ``AxiLiteMaster``
transaction: the thread blocks, the scheduler runs the transaction on the DUT's AXI4-Lite
ports, and the callback returns the read data and the response to the C (0 for OKAY; the AXI
response code, 2 for SLVERR, otherwise), where the host access layer turns a non-zero response
into ``rrt_access_error() != 0``, which the driver reports as ``RRT_ERR_BUS``. The poll hook
waits ``idle_cycles`` clock cycles. A Python exception inside a callback is kept, reported to
the C as an error, and raised by the test once the C returns.

Arguments (:func:`~hybrid_rrt.sim.tb_args`): ``library`` (the shared object of
:func:`build_host_library`), ``driver_header`` (the tree's ``rrt_driver.h``: the test takes the
``RRT_ERR_*`` codes from it), ``scenario`` (the Scenario dict the design was built from),
``regs`` (``RegisterMap.as_dict()``), ``base`` (``RRT_BASE_ADDRESS``: the C passes it to every
access), ``target`` (the TARGET the example was compiled to write), ``seed_xor`` (its
``RRT_EXAMPLE_SEED_XOR``); optional ``idle_cycles`` (default 50), ``settle`` (cycles after the
reset, default 100), ``max_cycles`` (simulated-time limit of one C call, default 2,000,000).

Tests, each from a hardware reset:

* ``example_main``: the example's ``main`` returns 0; its result (``rrt_example_result``) has no
  error, the seeds it wrote are the built-in ones XORed with ``seed_xor`` (and the
  configuration registers, read back here through cocotbext-axi, hold them), COUNT and the records
  it read are ``target``, its 64-bit cycle count equals the cycles BUSY was high, its per-core
  counts match the records; the roadmap it read (``rrt_example_roadmap``) equals the golden
  model (:func:`~hybrid_rrt.model.check_roadmap`) of the plan with the new seeds; the interrupt
  line rose and the example's write to STATUS.IRQ dropped it.
* ``driver_errors``: an access answered SLVERR is seen by the C: ``rrt_write`` to the read-only
  ID and ``rrt_read`` of an unmapped offset return ``RRT_ERR_BUS`` (and STATUS.BUS_ERROR is
  set; ``rrt_clear_status`` clears it); while a run is on, ``rrt_configure_core`` and
  ``rrt_set_target`` return ``RRT_ERR_BUSY`` without a bus error; ``rrt_read_record`` beyond
  DEPTH returns ``RRT_ERR_RANGE`` without an access; ``rrt_wait_done``, ``rrt_soft_reset``,
  ``rrt_count`` and ``rrt_probe`` work.

The B and R channels are checked against the stream rule throughout
(:func:`~hybrid_rrt.sim.streams.cocotb_monitor`). Output: ``cycles``, ``count``,
``nodes_per_core``, ``accesses`` (bus transactions of the example) and each test's ``*_ok``.
"""

import ctypes
import dataclasses
import re
import shutil
import subprocess
from pathlib import Path

import cocotb
from cocotb.task import bridge, resume
from cocotb.triggers import ClockCycles, RisingEdge, with_timeout

from ..gateware import CLOCK_PERIOD_NS
from ..gateware.axi import CONTROL_BITS, OKAY, REGISTERS, SLVERR, STATUS_BITS, RegisterMap
from ..model import check_roadmap
from ..scenario import Scenario
from . import tb_args, tb_output
from .tb_axi import AxiBus, count_busy

__all__ = [
    "HOST_ACCESS_H",
    "HOST_ACCESS_C",
    "HOST_CFLAGS",
    "build_host_library",
    "driver_error_codes",
]

#: Forced into every host compilation of the driver (``-include``).
HOST_ACCESS_H = """\
/* Host build of rrt_driver.c for hybrid_rrt.sim.tb_driver: register accesses go to callbacks. */
#ifndef RRT_HOST_ACCESS_H
#define RRT_HOST_ACCESS_H
#include <stdint.h>

#define RRT_USER_ACCESS 1
uint32_t rrt_read32(uintptr_t base, uint32_t off);
void rrt_write32(uintptr_t base, uint32_t off, uint32_t value);
int rrt_access_error(uintptr_t base);
void rrt_host_idle(uintptr_t base);
#define RRT_POLL_HOOK(base) rrt_host_idle(base)

/* A callback returns 0 (OKAY) or the error response of the access. */
typedef int (*rrt_host_read_fn)(uintptr_t base, uint32_t off, uint32_t *value);
typedef int (*rrt_host_write_fn)(uintptr_t base, uint32_t off, uint32_t value);
typedef void (*rrt_host_idle_fn)(uintptr_t base);
void rrt_host_connect(rrt_host_read_fn read, rrt_host_write_fn write, rrt_host_idle_fn idle);
#endif
"""

#: The host access layer: the callbacks, and the error flag ``rrt_access_error`` reports.
HOST_ACCESS_C = """\
#include "rrt_host_access.h"

static rrt_host_read_fn host_read;
static rrt_host_write_fn host_write;
static rrt_host_idle_fn host_idle;
static unsigned failed;                 /* accesses answered with an error since the last check */

void rrt_host_connect(rrt_host_read_fn read, rrt_host_write_fn write, rrt_host_idle_fn idle)
{
    host_read = read;
    host_write = write;
    host_idle = idle;
    failed = 0;
}

uint32_t rrt_read32(uintptr_t base, uint32_t off)
{
    uint32_t value = 0;
    if (!host_read || host_read(base, off, &value) != 0)
        failed++;
    return value;
}

void rrt_write32(uintptr_t base, uint32_t off, uint32_t value)
{
    if (!host_write || host_write(base, off, value) != 0)
        failed++;
}

int rrt_access_error(uintptr_t base)
{
    int e = failed != 0;
    (void)base;
    failed = 0;
    return e;
}

void rrt_host_idle(uintptr_t base)
{
    if (host_idle)
        host_idle(base);
}
"""

#: Host compiler flags (with ``-include rrt_host_access.h -I <tree>`` and the ``-D`` options).
HOST_CFLAGS = ("-shared", "-fPIC", "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror")


def build_host_library(tree, out, *, defines=None, cc=None):
    """Compile ``rrt_driver.c`` and ``rrt_example.c`` of build tree ``tree`` with the host
    access layer into the shared object ``out/librrt_host.so`` (returned). ``defines`` maps
    macro names (e.g. ``RRT_EXAMPLE_TARGET``) to values; ``cc`` defaults to ``gcc`` or ``cc``
    on PATH. Raises ``FileNotFoundError`` without a compiler and ``CalledProcessError`` (its
    output attached) when the compilation fails."""
    tree, out = Path(tree), Path(out)
    cc = cc or shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        raise FileNotFoundError("no host C compiler (gcc or cc) on PATH")
    out.mkdir(parents=True, exist_ok=True)
    (out / "rrt_host_access.h").write_text(HOST_ACCESS_H)
    (out / "rrt_host_access.c").write_text(HOST_ACCESS_C)
    lib = out / "librrt_host.so"
    cmd = [
        cc,
        *HOST_CFLAGS,
        "-include",
        str(out / "rrt_host_access.h"),
        "-I",
        str(tree),
        "-I",
        str(out),
    ]
    cmd += [f"-D{k}={v}" for k, v in (defines or {}).items()]
    cmd += [
        str(tree / "rrt_driver.c"),
        str(tree / "rrt_example.c"),
        str(out / "rrt_host_access.c"),
        "-o",
        str(lib),
    ]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return lib


def driver_error_codes(header_text):
    """``{"OK": 0, "BUS": -1, ...}``: the return codes ``rrt_driver.h`` defines."""
    codes = {"OK": int(re.search(r"^#define RRT_OK\s+(\d+)", header_text, re.M)[1])}
    for name, value in re.findall(r"^#define RRT_ERR_(\w+)\s+\((-\d+)\)", header_text, re.M):
        codes[name] = int(value)
    return codes


# -- the cocotb tests -------------------------------------------------------------------------

REQUIRED = ("library", "driver_header", "scenario", "regs", "base", "target", "seed_xor")
OPTIONAL = {"idle_cycles": 50, "settle": 100, "max_cycles": 2_000_000}

BUSY = 1 << STATUS_BITS["BUSY"]
DONE = 1 << STATUS_BITS["DONE"]
IRQ = 1 << STATUS_BITS["IRQ"]
REFUSED = 1 << STATUS_BITS["REFUSED"]
BUS_ERROR = 1 << STATUS_BITS["BUS_ERROR"]
IRQ_EN = 1 << CONTROL_BITS["IRQ_EN"]

UPTR = ctypes.c_size_t  # uintptr_t
READ_FN = ctypes.CFUNCTYPE(ctypes.c_int, UPTR, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint32))
WRITE_FN = ctypes.CFUNCTYPE(ctypes.c_int, UPTR, ctypes.c_uint32, ctypes.c_uint32)
IDLE_FN = ctypes.CFUNCTYPE(None, UPTR)


class Bench(AxiBus):
    """The DUT, an AxiLiteMaster (:class:`~.tb_axi.AxiBus`), and the C library connected to
    it."""

    def __init__(self, dut, args):
        self.dut = dut
        self.args = args
        self.plan = Scenario.from_dict(args["scenario"]).plan()
        d = args["regs"]
        self.regs = RegisterMap(
            self.plan.kinematics,
            n=d["n"],
            depth=d["depth"],
            index_bits=d["index_bits"],
            core_bits=d["core_bits"],
            coord_bits=d["coord_bits"],
            map_shape=d.get("map_shape"),
        )
        self.codes = driver_error_codes(Path(args["driver_header"]).read_text())
        self.base = args["base"]
        self.master = None
        self.log = []  # (kind, offset, value, resp) of every C access
        self.error = None  # the first exception inside a callback
        self.lib = ctypes.CDLL(args["library"])
        self._declare()
        self._callbacks = (READ_FN(self._c_read), WRITE_FN(self._c_write), IDLE_FN(self._c_idle))
        self.lib.rrt_host_connect(*self._callbacks)

    def _declare(self):
        lib, u32, p32 = self.lib, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint32)
        sigs = {
            "main": [],
            "rrt_read": [UPTR, u32, p32],
            "rrt_write": [UPTR, u32, u32],
            "rrt_probe": [UPTR],
            "rrt_status": [UPTR, p32],
            "rrt_clear_status": [UPTR],
            "rrt_configure_core": [UPTR, u32, p32],
            "rrt_set_target": [UPTR, u32],
            "rrt_start": [UPTR, ctypes.c_int],
            "rrt_wait_done": [UPTR, u32, p32],
            "rrt_count": [UPTR, p32],
            "rrt_soft_reset": [UPTR, ctypes.c_int],
        }
        for name, argtypes in sigs.items():
            fn = getattr(lib, name)
            fn.argtypes, fn.restype = argtypes, ctypes.c_int
        lib.rrt_host_connect.argtypes = [READ_FN, WRITE_FN, IDLE_FN]
        lib.rrt_host_connect.restype = None
        n, s = self.regs.n, len(self.regs.record_fields) - 3

        class Result(ctypes.Structure):
            _fields_ = [
                ("error", ctypes.c_int32),
                ("status", u32),
                ("cycles", ctypes.c_uint64),
                ("count", u32),
                ("read", u32),
                ("seeds", u32 * n),
                ("nodes_per_core", u32 * n),
            ]

        class Record(ctypes.Structure):
            _fields_ = [
                ("core", u32),
                ("index", u32),
                ("parent", u32),
                ("state", ctypes.c_int32 * s),
            ]

        self.Record = Record
        lib.rrt_read_record.argtypes = [UPTR, u32, ctypes.POINTER(Record)]
        lib.rrt_read_record.restype = ctypes.c_int
        self.result = Result.in_dll(lib, "rrt_example_result")
        self.roadmap = (Record * self.regs.depth).in_dll(lib, "rrt_example_roadmap")

    async def _idle(self):
        await ClockCycles(self.dut.clk, self.args["idle_cycles"])

    # the callbacks: in the C's bridge thread; resume() runs the coroutine in the scheduler
    def _c_read(self, base, off, value_p):
        try:
            assert base == self.base, f"the C read at base {base:#x}, not {self.base:#x}"
            value, resp = resume(self.read)(off)
            value_p[0] = value
            self.log.append(("R", off, value, resp))
            return resp
        except BaseException as exc:  # noqa: BLE001
            self.error = self.error or exc
            return -1

    def _c_write(self, base, off, value):
        try:
            assert base == self.base, f"the C wrote at base {base:#x}, not {self.base:#x}"
            resp = resume(self.write)(off, value)
            self.log.append(("W", off, value, resp))
            return resp
        except BaseException as exc:  # noqa: BLE001
            self.error = self.error or exc
            return -1

    def _c_idle(self, base):
        try:
            resume(self._idle)()
        except BaseException as exc:  # noqa: BLE001
            self.error = self.error or exc

    async def call(self, name, *args):
        """Run C function ``name`` in a bridge thread; returns what it returns."""
        fn = getattr(self.lib, name)

        def blocking():
            return fn(*args)

        blocking.__qualname__ = f"c_{name}"
        limit = CLOCK_PERIOD_NS * self.args["max_cycles"]
        rc = await with_timeout(bridge(blocking)(), limit, "ns")
        if self.error is not None:
            raise self.error
        return rc

    def code(self, name):
        return self.codes[name]


async def watch_irq(dut, box):
    await RisingEdge(dut.irq)
    box[0] = True


@cocotb.test()
async def example_main(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    regs = b.regs
    busy, irq = [0], [False]
    monitors = [cocotb.start_soon(count_busy(dut, busy)), cocotb.start_soon(watch_irq(dut, irq))]
    rc = await b.call("main")
    for m in monitors:
        m.cancel()
    res = b.result
    assert res.error == b.code("OK"), f"rrt_example_result.error = {res.error}"
    assert rc == 0, f"main returned {rc}"
    target = b.args["target"]
    # the seeds: the built-in ones XORed, and really in the configuration registers
    want = [c.seed ^ b.args["seed_xor"] for c in b.plan.configs]
    assert list(res.seeds) == want, f"seeds {list(res.seeds)}, not {want}"
    for k in range(regs.n):
        got = await b.read_ok(regs.config_address(k, "seed"))
        assert got == want[k], f"core {k}'s seed register holds {got:#x}"
    assert await b.read_ok(REGISTERS["TARGET"]) == target
    assert res.count == target and res.read == target, (res.count, res.read)
    assert res.cycles == busy[0] and res.cycles > 0, (
        f"the C read {res.cycles} cycles, BUSY was high {busy[0]}"
    )
    assert res.status == DONE, f"STATUS {res.status:#x} after the example"
    assert irq[0], "the interrupt line never rose"
    assert int(dut.irq.value) == 0, "the example's STATUS.IRQ write did not drop the line"
    assert await b.read_ok(REGISTERS["CONTROL"]) == IRQ_EN
    records = [(r.core, r.index, r.parent, tuple(r.state)) for r in b.roadmap[: res.read]]
    per_core = [sum(1 for r in records if r[0] == k) for k in range(regs.n)]
    assert list(res.nodes_per_core) == per_core, (list(res.nodes_per_core), per_core)
    assert min(per_core) > 0, per_core
    configs = [dataclasses.replace(c, seed=s) for c, s in zip(b.plan.configs, want)]
    check = check_roadmap(records, configs)
    assert check.ok, f"the roadmap the C read differs from the model: {check.errors[:3]}"
    # the records the C read are the window's (read here through cocotbext-axi)
    for i in (0, res.read // 2, res.read - 1):
        words = [await b.read_ok(regs.record_address(i, f["name"])) for f in regs.record_fields]
        assert regs.decode_record(words) == records[i], f"record {i}"
    writes = [e for e in b.log if e[0] == "W"]
    assert all(e[3] == OKAY for e in b.log), [e for e in b.log if e[3] != OKAY][:3]
    assert len(writes) >= regs.n * (len(regs.config_fields) + 1) + 3, len(writes)
    tb_output(
        cycles=res.cycles,
        count=res.count,
        nodes_per_core=per_core,
        accesses=len(b.log),
        example_main_ok=True,
    )


@cocotb.test()
async def driver_errors(dut):
    b = Bench(dut, tb_args(required=REQUIRED, optional=OPTIONAL))
    await b.reset()
    regs = b.regs
    base = b.base
    value = ctypes.c_uint32(0xDEADBEEF)
    assert await b.call("rrt_probe", base) == b.code("OK")
    # SLVERR, seen by the C: a write to a read-only register, a read of a hole
    assert await b.call("rrt_write", base, REGISTERS["ID"], 0) == b.code("BUS")
    assert b.log[-1][0] == "W" and b.log[-1][3] == SLVERR
    hole = max(REGISTERS.values()) + 4
    assert await b.call("rrt_read", base, hole, ctypes.byref(value)) == b.code("BUS")
    assert b.log[-1] == ("R", hole, 0, SLVERR) and value.value == 0
    assert await b.read_ok(REGISTERS["STATUS"]) & BUS_ERROR
    assert await b.call("rrt_clear_status", base) == b.code("OK")
    assert await b.read_ok(REGISTERS["STATUS"]) == 0
    assert await b.call("rrt_read", base, REGISTERS["ID"], ctypes.byref(value)) == 0
    assert value.value == b.args["regs"]["id"]
    # beyond DEPTH: refused by the driver, no access
    n_log = len(b.log)
    rec = b.Record()
    assert await b.call("rrt_read_record", base, regs.depth, ctypes.byref(rec)) == b.code("RANGE")
    assert len(b.log) == n_log
    # a run in progress: the driver refuses configuration before the slave would
    assert await b.call("rrt_start", base, 1) == b.code("OK")
    words = (ctypes.c_uint32 * len(regs.config_fields))(*range(len(regs.config_fields)))
    n_log = len(b.log)
    assert await b.call("rrt_configure_core", base, 0, words) == b.code("BUSY")
    assert await b.call("rrt_set_target", base, 5) == b.code("BUSY")
    assert all(e[0] == "R" and e[3] == OKAY for e in b.log[n_log:]), b.log[n_log:]
    status = ctypes.c_uint32(0)
    assert await b.call("rrt_wait_done", base, 0, ctypes.byref(status)) == b.code("OK")
    assert status.value & (DONE | IRQ) == DONE | IRQ and not status.value & REFUSED
    count = ctypes.c_uint32(0)
    assert await b.call("rrt_count", base, ctypes.byref(count)) == b.code("OK")
    assert count.value == await b.read_ok(REGISTERS["TARGET"]) > 0, count.value
    assert await b.call("rrt_soft_reset", base, 1) == b.code("OK")
    assert await b.call("rrt_count", base, ctypes.byref(count)) == b.code("OK")
    assert count.value == 0
    assert await b.read_ok(REGISTERS["STATUS"]) == 0
    tb_output(driver_errors_ok=True)

/* rrt_driver.h: a small bare-metal driver for the RRT accelerator (rrt_axi).
 *
 * Part of hybrid_rrt: `hybrid-rrt build zedboard` copies it, unchanged, into every build tree.
 * Generic: every offset, bit and design constant it uses comes from the tree's generated
 * rrt_axi.h, so it serves any generated design (any number of cores, robot or roadmap depth).
 * Freestanding C99: it needs <stdint.h> only, and no C library.
 *
 * Register access
 *   rrt_read32(base, off), rrt_write32(base, off, value) and rrt_access_error(base) do every
 *   access. By default they are volatile 32-bit accesses at base + off (bare metal: base is
 *   RRT_BASE_ADDRESS; on Linux pass a /dev/mem or UIO mapping as base) and rrt_access_error() is
 *   0: on the Zynq an SLVERR reaches the CPU as an abort (a data abort for a read, an
 *   asynchronous abort for a write), never as a value, and the sticky STATUS bits REFUSED and
 *   BUS_ERROR record it (the driver checks them too). To run the driver over anything else (a
 *   simulator, a debugger link), define RRT_USER_ACCESS and declare all three, as functions or
 *   macros, before this header is included (e.g. in a header given to the compiler with
 *   -include): rrt_access_error(base) returns nonzero, and forgets, when an access since its
 *   previous call was answered with an error.
 *
 * Waiting for the end of a run
 *   rrt_wait_done() polls STATUS.IRQ, the bit that drives the interrupt line (IRQ_F2P[0], GIC
 *   ID 61, level-high, when CONTROL.IRQ_EN is set), and calls RRT_POLL_HOOK(base) between two
 *   polls (default: nothing; define it before including this header, e.g. as a delay). No GIC
 *   setup is done here: an interrupt handler of your own must write RRT_STATUS_IRQ to STATUS
 *   (rrt_ack_irq) to drop the line.
 *
 * Every function returns RRT_OK (0) or a negative RRT_ERR_*.
 */
#ifndef RRT_DRIVER_H
#define RRT_DRIVER_H

#include <stdint.h>
#include "rrt_axi.h"

#ifndef RRT_USER_ACCESS
static inline uint32_t rrt_read32(uintptr_t base, uint32_t off)
{
    return *(volatile const uint32_t *)(base + off);
}

static inline void rrt_write32(uintptr_t base, uint32_t off, uint32_t value)
{
    *(volatile uint32_t *)(base + off) = value;
}

static inline int rrt_access_error(uintptr_t base)
{
    (void)base;
    return 0;
}
#endif

#ifndef RRT_POLL_HOOK
#define RRT_POLL_HOOK(base) ((void)(base))
#endif

#define RRT_OK           0
#define RRT_ERR_BUS      (-1)   /* an access answered SLVERR, or STATUS.BUS_ERROR is set */
#define RRT_ERR_ID       (-2)   /* ID is not RRT_ID_VALUE: no accelerator at base */
#define RRT_ERR_DESIGN   (-3)   /* a design register differs from rrt_axi.h: another bitstream */
#define RRT_ERR_BUSY     (-4)   /* a run is in progress: configuration writes would be refused */
#define RRT_ERR_REFUSED  (-5)   /* STATUS.REFUSED: a configuration write was refused */
#define RRT_ERR_TIMEOUT  (-6)   /* rrt_wait_done() polled max_polls times */
#define RRT_ERR_RANGE    (-7)   /* a core or record index out of range */
#define RRT_ERR_RUN      (-8)   /* a run file that is malformed or made for another design */
#define RRT_ERR_NO_MAP   (-9)   /* the design has no map window (RRT_MAP_WORDS is 0) */


/* One roadmap record as read from the window (signed fields sign-extended by the slave). */
typedef struct {
    uint32_t core;                           /* the core that grew the node */
    uint32_t index;                          /* its index in that core's tree */
    uint32_t parent;                         /* the parent's index in the same tree */
    int32_t state[RRT_RM_STATE_WORDS];       /* raw state, fields in RRT_RM_STATE_OFFSETS order */
} rrt_record_t;

/* One checked access: RRT_ERR_BUS when rrt_access_error() reports the access failed. */
int rrt_read(uintptr_t base, uint32_t off, uint32_t *value);
int rrt_write(uintptr_t base, uint32_t off, uint32_t value);

/* ID, then every design register (INFO, ARCH, DEPTH, CFG_BASE, ...) against rrt_axi.h. */
int rrt_probe(uintptr_t base);
int rrt_status(uintptr_t base, uint32_t *status);
/* Clear the sticky STATUS bits IRQ, REFUSED and BUS_ERROR. */
int rrt_clear_status(uintptr_t base);
/* Write core's RRT_CFG_WORDS words (in RRT_CFG_OFFSETS order; see RRT_BUILTIN_CONFIG);
 * RRT_ERR_BUSY, before any write, while a run is in progress. */
int rrt_configure_core(uintptr_t base, uint32_t core, const uint32_t words[RRT_CFG_WORDS]);
int rrt_read_config(uintptr_t base, uint32_t core, uint32_t words[RRT_CFG_WORDS]);
/* The map window: count must be RRT_MAP_WORDS; bit j of word w is cell 32 w + j (1 blocked).
 * RRT_ERR_NO_MAP without a map window, RRT_ERR_BUSY (before any write) during a run. Each
 * word takes the slave 32 cycles (one cell per cycle); the bus waits meanwhile. */
int rrt_load_map(uintptr_t base, const uint32_t *words, uint32_t count);
/* A whole run file of `words` words: checked (magic, version, size, checksum, and N, the
 * configuration words, the map words, the robot, the grid, the tree capacity and the register
 * map against rrt_axi.h: RRT_ERR_RUN before any write), then the accelerator is soft-reset
 * (a new exploration: a run in progress ends, every unit from its reset state; IRQ_EN kept)
 * and the map, every core's configuration and TARGET are written (RRT_ERR_BUSY during a run).
 * Then rrt_start. */
int rrt_load_run(uintptr_t base, const uint32_t *run, uint32_t words);
/* TARGET (RRT_ERR_BUSY while a run is in progress). */
int rrt_set_target(uintptr_t base, uint32_t target);
/* CONTROL = START, with IRQ_EN if irq_enable. */
int rrt_start(uintptr_t base, int irq_enable);
/* Poll STATUS until IRQ (the end of a run) is set, at most max_polls times (0: no limit);
 * *status (may be NULL) gets the last STATUS read: DONE | IRQ, and INCOMPLETE when every core
 * filled up before TARGET. */
int rrt_wait_done(uintptr_t base, uint32_t max_polls, uint32_t *status);
/* Write 1 to STATUS.IRQ: the interrupt line drops. */
int rrt_ack_irq(uintptr_t base);
/* The 64-bit cycle counter: CYCLES_LO (which latches the high word), then CYCLES_HI. */
int rrt_cycles(uintptr_t base, uint64_t *cycles);
/* COUNT: records in the roadmap. */
int rrt_count(uintptr_t base, uint32_t *count);
/* Record i of the window (0 <= i < RRT_DEPTH; records at or beyond COUNT are stale). */
int rrt_read_record(uintptr_t base, uint32_t i, rrt_record_t *record);
/* The first min(COUNT, max) records into records; *count gets how many were read. */
int rrt_read_roadmap(uintptr_t base, rrt_record_t *records, uint32_t max, uint32_t *count);
/* CONTROL.SOFT_RESET: ends a run, clears COUNT, CYCLES and IRQ; keeps the configuration,
 * TARGET and the sticky error bits. Keeps IRQ_EN as irq_enable says. */
int rrt_soft_reset(uintptr_t base, int irq_enable);

#endif /* RRT_DRIVER_H */

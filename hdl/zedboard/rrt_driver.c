/* rrt_driver.c: the driver of rrt_driver.h (part of hybrid_rrt, copied into every build tree).
 * Offsets, bits and design constants come from rrt_axi.h only. */
#include "rrt_driver.h"

#define RRT_TRY(expr)             \
    do {                          \
        int rrt_err_ = (expr);    \
        if (rrt_err_ != RRT_OK)   \
            return rrt_err_;      \
    } while (0)

static const uint32_t cfg_offsets[RRT_CFG_WORDS] = RRT_CFG_OFFSETS;
static const uint32_t state_offsets[RRT_RM_STATE_WORDS] = RRT_RM_STATE_OFFSETS;

int rrt_read(uintptr_t base, uint32_t off, uint32_t *value)
{
    *value = rrt_read32(base, off);
    return rrt_access_error(base) ? RRT_ERR_BUS : RRT_OK;
}

int rrt_write(uintptr_t base, uint32_t off, uint32_t value)
{
    rrt_write32(base, off, value);
    return rrt_access_error(base) ? RRT_ERR_BUS : RRT_OK;
}

static int expect(uintptr_t base, uint32_t off, uint32_t want, int err)
{
    uint32_t v;
    RRT_TRY(rrt_read(base, off, &v));
    return v == want ? RRT_OK : err;
}

int rrt_probe(uintptr_t base)
{
    RRT_TRY(expect(base, RRT_REG_ID, RRT_ID_VALUE, RRT_ERR_ID));
    RRT_TRY(expect(base, RRT_REG_INFO, RRT_INFO, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_ARCH, RRT_ARCH, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_DEPTH, RRT_DEPTH, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_CFG_BASE, RRT_CFG_BASE, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_CFG_STRIDE, RRT_CFG_STRIDE, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_RM_BASE, RRT_RM_BASE, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_RM_STRIDE, RRT_RM_STRIDE, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_MAP_BASE, RRT_MAP_BASE, RRT_ERR_DESIGN));
    RRT_TRY(expect(base, RRT_REG_MAP_WORDS, RRT_MAP_WORDS, RRT_ERR_DESIGN));
    return expect(base, RRT_REG_MAP_SHAPE, RRT_MAP_SHAPE, RRT_ERR_DESIGN);
}

int rrt_status(uintptr_t base, uint32_t *status)
{
    return rrt_read(base, RRT_REG_STATUS, status);
}

int rrt_clear_status(uintptr_t base)
{
    return rrt_write(base, RRT_REG_STATUS,
                     RRT_STATUS_IRQ | RRT_STATUS_REFUSED | RRT_STATUS_BUS_ERROR);
}

/* RRT_ERR_BUSY while a run is in progress (a configuration write would be refused). */
static int idle(uintptr_t base)
{
    uint32_t s;
    RRT_TRY(rrt_status(base, &s));
    return (s & RRT_STATUS_BUSY) ? RRT_ERR_BUSY : RRT_OK;
}

/* After configuration writes: the sticky error bits say whether one was refused. */
static int check_sticky(uintptr_t base)
{
    uint32_t s;
    RRT_TRY(rrt_status(base, &s));
    if (s & RRT_STATUS_REFUSED)
        return RRT_ERR_REFUSED;
    return (s & RRT_STATUS_BUS_ERROR) ? RRT_ERR_BUS : RRT_OK;
}

int rrt_configure_core(uintptr_t base, uint32_t core, const uint32_t words[RRT_CFG_WORDS])
{
    uint32_t j;
    if (core >= RRT_N_CORES)
        return RRT_ERR_RANGE;
    RRT_TRY(idle(base));
    for (j = 0; j < RRT_CFG_WORDS; j++)
        RRT_TRY(rrt_write(base, RRT_CFG(core, cfg_offsets[j]), words[j]));
    return check_sticky(base);
}

int rrt_read_config(uintptr_t base, uint32_t core, uint32_t words[RRT_CFG_WORDS])
{
    uint32_t j;
    if (core >= RRT_N_CORES)
        return RRT_ERR_RANGE;
    for (j = 0; j < RRT_CFG_WORDS; j++)
        RRT_TRY(rrt_read(base, RRT_CFG(core, cfg_offsets[j]), &words[j]));
    return RRT_OK;
}

int rrt_load_map(uintptr_t base, const uint32_t *words, uint32_t count)
{
    uint32_t w;
    if (RRT_MAP_WORDS == 0u)
        return RRT_ERR_NO_MAP;
    if (count != RRT_MAP_WORDS)
        return RRT_ERR_RANGE;
    RRT_TRY(idle(base));
    for (w = 0; w < count; w++)
        RRT_TRY(rrt_write(base, RRT_MAP_BASE + (uint32_t)sizeof(uint32_t) * w, words[w]));
    return check_sticky(base);
}

/* A run file's header words (hybrid_rrt.zedboard.runfile). */
enum { RUN_MAGIC, RUN_VERSION, RUN_HEADER, RUN_TOTAL, RUN_CORES, RUN_CFG_WORDS, RUN_MAP_WORDS,
       RUN_TARGET, RUN_KINEMATICS, RUN_GRID_X, RUN_GRID_Y, RUN_GRID_Z, RUN_CAPACITY, RUN_ID };

int rrt_load_run(uintptr_t base, const uint32_t *run, uint32_t words)
{
    uint32_t i, k, sum = 0;
    const uint32_t *cfg;
    if (RRT_MAP_WORDS == 0u)
        return RRT_ERR_NO_MAP;
    if (words != RRT_RUN_WORDS_DESIGN)              /* also: every index below is in range */
        return RRT_ERR_RUN;
    if (run[RUN_MAGIC] != RRT_RUN_MAGIC || run[RUN_VERSION] != RRT_RUN_VERSION ||
        run[RUN_HEADER] != RRT_RUN_HEADER || run[RUN_TOTAL] != words)
        return RRT_ERR_RUN;
    for (i = 0; i + 1 < words; i++)
        sum += run[i];
    if (sum != run[words - 1])                      /* the checksum: a damaged file */
        return RRT_ERR_RUN;
    if (run[RUN_CORES] != RRT_N_CORES || run[RUN_CFG_WORDS] != RRT_CFG_WORDS ||
        run[RUN_MAP_WORDS] != RRT_MAP_WORDS || run[RUN_KINEMATICS] != (RRT_INFO >> 24) ||
        run[RUN_GRID_X] != RRT_GRID_X || run[RUN_GRID_Y] != RRT_GRID_Y ||
        run[RUN_GRID_Z] != RRT_GRID_Z || run[RUN_CAPACITY] != RRT_CAPACITY ||
        run[RUN_ID] != RRT_ID_VALUE)
        return RRT_ERR_RUN;                         /* made for another design */
    /* a new exploration: a run in progress ends, every unit starts from its reset state */
    RRT_TRY(idle(base));
    RRT_TRY(rrt_read(base, RRT_REG_CONTROL, &k));
    RRT_TRY(rrt_soft_reset(base, (k & RRT_CONTROL_IRQ_EN) != 0));
    RRT_TRY(rrt_load_map(base, run + RRT_RUN_HEADER, RRT_MAP_WORDS));
    cfg = run + RRT_RUN_HEADER + RRT_MAP_WORDS;
    for (k = 0; k < RRT_N_CORES; k++)
        RRT_TRY(rrt_configure_core(base, k, cfg + k * RRT_CFG_WORDS));
    return rrt_set_target(base, run[RUN_TARGET]);
}

int rrt_set_target(uintptr_t base, uint32_t target)
{
    RRT_TRY(idle(base));
    RRT_TRY(rrt_write(base, RRT_REG_TARGET, target));
    return check_sticky(base);
}

int rrt_start(uintptr_t base, int irq_enable)
{
    return rrt_write(base, RRT_REG_CONTROL,
                     RRT_CONTROL_START | (irq_enable ? RRT_CONTROL_IRQ_EN : 0u));
}

int rrt_wait_done(uintptr_t base, uint32_t max_polls, uint32_t *status)
{
    uint32_t polls = 0, s;
    for (;;) {
        RRT_TRY(rrt_status(base, &s));
        if (status)
            *status = s;
        if (s & RRT_STATUS_IRQ)
            return RRT_OK;
        if (max_polls != 0 && ++polls >= max_polls)
            return RRT_ERR_TIMEOUT;
        RRT_POLL_HOOK(base);
    }
}

int rrt_ack_irq(uintptr_t base)
{
    return rrt_write(base, RRT_REG_STATUS, RRT_STATUS_IRQ);
}

int rrt_cycles(uintptr_t base, uint64_t *cycles)
{
    uint32_t lo, hi;
    RRT_TRY(rrt_read(base, RRT_REG_CYCLES_LO, &lo));      /* latches CYCLES_HI */
    RRT_TRY(rrt_read(base, RRT_REG_CYCLES_HI, &hi));
    *cycles = (uint64_t)hi << 32 | lo;
    return RRT_OK;
}

int rrt_count(uintptr_t base, uint32_t *count)
{
    return rrt_read(base, RRT_REG_COUNT, count);
}

int rrt_read_record(uintptr_t base, uint32_t i, rrt_record_t *record)
{
    uint32_t j, v;
    if (i >= RRT_DEPTH)
        return RRT_ERR_RANGE;
    RRT_TRY(rrt_read(base, RRT_RM(i, RRT_RM_CORE), &record->core));
    RRT_TRY(rrt_read(base, RRT_RM(i, RRT_RM_INDEX), &record->index));
    RRT_TRY(rrt_read(base, RRT_RM(i, RRT_RM_PARENT), &record->parent));
    for (j = 0; j < RRT_RM_STATE_WORDS; j++) {
        RRT_TRY(rrt_read(base, RRT_RM(i, state_offsets[j]), &v));
        record->state[j] = (int32_t)v;
    }
    return RRT_OK;
}

int rrt_read_roadmap(uintptr_t base, rrt_record_t *records, uint32_t max, uint32_t *count)
{
    uint32_t n, i;
    *count = 0;
    RRT_TRY(rrt_count(base, &n));
    if (n > max)
        n = max;
    for (i = 0; i < n; i++) {
        RRT_TRY(rrt_read_record(base, i, &records[i]));
        *count = i + 1;
    }
    return RRT_OK;
}

int rrt_soft_reset(uintptr_t base, int irq_enable)
{
    return rrt_write(base, RRT_REG_CONTROL,
                     RRT_CONTROL_SOFT_RESET | (irq_enable ? RRT_CONTROL_IRQ_EN : 0u));
}

/* rrt_example.c: one run of the RRT accelerator from bare-metal code on the PS (part of
 * hybrid_rrt, copied into every build tree; it uses rrt_driver.h and rrt_axi.h only).
 *
 * rrt_example() checks the design registers against rrt_axi.h, writes every core's built-in
 * configuration (RRT_BUILTIN_CONFIG) with its seed changed (XORed with RRT_EXAMPLE_SEED_XOR:
 * another random stream on the same starts and regions), sets TARGET, enables the interrupt,
 * starts, waits for the interrupt by polling STATUS.IRQ, reads CYCLES_LO/HI and COUNT, reads the
 * roadmap into rrt_example_roadmap and counts its records per core, and clears the interrupt.
 * The results are left in rrt_example_result (inspect them with a debugger, or print them from
 * your own main). main() runs it at RRT_EXAMPLE_BASE and returns 0 when everything succeeded.
 *
 * Build it with the startup code and linker script of your BSP (e.g. the Xilinx standalone
 * BSP), for example: arm-none-eabi-gcc -mcpu=cortex-a9 -ffreestanding -O2 -c rrt_driver.c
 * rrt_example.c. Compile-time settings (-D...):
 *   RRT_EXAMPLE_BASE      the slave's address (default RRT_BASE_ADDRESS)
 *   RRT_EXAMPLE_TARGET    the TARGET written (default RRT_TARGET_RESET)
 *   RRT_EXAMPLE_SEED_XOR  XORed into every core's seed (default 0x5EED; 0: the built-in seeds)
 *   RRT_EXAMPLE_MAX_POLLS polls of STATUS before giving up (default 0: wait for ever)
 *   RRT_EXAMPLE_RUN       a run file as a C header (hybrid-rrt configure --out run.h), e.g.
 *                         -DRRT_EXAMPLE_RUN='"run.h"': the example loads it (rrt_load_run: the
 *                         map, every core's configuration and TARGET) instead of writing the
 *                         built-in configuration; the seed and target settings do not apply
 */
#include "rrt_driver.h"

#ifndef RRT_EXAMPLE_BASE
#define RRT_EXAMPLE_BASE RRT_BASE_ADDRESS
#endif
#ifndef RRT_EXAMPLE_TARGET
#define RRT_EXAMPLE_TARGET RRT_TARGET_RESET
#endif
#ifndef RRT_EXAMPLE_SEED_XOR
#define RRT_EXAMPLE_SEED_XOR 0x5EEDu
#endif
#ifndef RRT_EXAMPLE_MAX_POLLS
#define RRT_EXAMPLE_MAX_POLLS 0u
#endif

struct rrt_example_result {
    int32_t error;                          /* RRT_OK, or the RRT_ERR_* that stopped the run */
    uint32_t status;                        /* STATUS at the end: DONE | IRQ (| INCOMPLETE) */
    uint64_t cycles;                        /* the cycle counter: the run's length */
    uint32_t count;                         /* COUNT: records in the roadmap */
    uint32_t read;                          /* records read into rrt_example_roadmap */
    uint32_t seeds[RRT_N_CORES];            /* the seed written to each core */
    uint32_t nodes_per_core[RRT_N_CORES];   /* records of each core in the roadmap */
};

struct rrt_example_result rrt_example_result;
rrt_record_t rrt_example_roadmap[RRT_DEPTH];

int rrt_example(uintptr_t base, struct rrt_example_result *res);
int main(void);

#ifdef RRT_EXAMPLE_RUN
#include RRT_EXAMPLE_RUN
#else
static const uint32_t builtin[RRT_N_CORES][RRT_CFG_WORDS] = RRT_BUILTIN_CONFIG;
#endif

#define TRY(expr)                 \
    do {                          \
        int err_ = (expr);        \
        if (err_ != RRT_OK)       \
            return err_;          \
    } while (0)

static int run(uintptr_t base, struct rrt_example_result *res)
{
    uint32_t k, i;

    TRY(rrt_probe(base));               /* the bitstream is the design of rrt_axi.h */
    TRY(rrt_clear_status(base));        /* forget earlier interrupts and errors */
#ifdef RRT_EXAMPLE_RUN
    TRY(rrt_load_run(base, rrt_run, RRT_RUN_WORDS));   /* map, configuration, TARGET */
    for (k = 0; k < RRT_N_CORES; k++)
        TRY(rrt_read(base, RRT_CFG(k, RRT_CFG_SEED), &res->seeds[k]));
#else
    for (k = 0; k < RRT_N_CORES; k++) {
        uint32_t seed;
        TRY(rrt_configure_core(base, k, builtin[k]));   /* RRT_ERR_BUSY if a run is on */
        TRY(rrt_read(base, RRT_CFG(k, RRT_CFG_SEED), &seed));
        if ((seed ^ RRT_EXAMPLE_SEED_XOR) != 0)       /* 0 would lock the LFSR up */
            seed ^= RRT_EXAMPLE_SEED_XOR;
        TRY(rrt_write(base, RRT_CFG(k, RRT_CFG_SEED), seed));
        res->seeds[k] = seed;
    }
    TRY(rrt_set_target(base, RRT_EXAMPLE_TARGET));
#endif
    TRY(rrt_start(base, 1));            /* START with IRQ_EN: IRQ_F2P[0] rises at the end */
    TRY(rrt_wait_done(base, RRT_EXAMPLE_MAX_POLLS, &res->status));
    TRY(rrt_cycles(base, &res->cycles));
    TRY(rrt_count(base, &res->count));
    TRY(rrt_read_roadmap(base, rrt_example_roadmap, RRT_DEPTH, &res->read));
    for (i = 0; i < res->read; i++) {
        k = rrt_example_roadmap[i].core;
        if (k >= RRT_N_CORES)
            return RRT_ERR_RANGE;
        res->nodes_per_core[k]++;
    }
    TRY(rrt_ack_irq(base));
    TRY(rrt_status(base, &res->status));
    if (res->status & RRT_STATUS_BUS_ERROR)
        return RRT_ERR_BUS;
    return (res->status & RRT_STATUS_REFUSED) ? RRT_ERR_REFUSED : RRT_OK;
}

int rrt_example(uintptr_t base, struct rrt_example_result *res)
{
    uint32_t k;
    res->status = 0;
    res->cycles = 0;
    res->count = 0;
    res->read = 0;
    for (k = 0; k < RRT_N_CORES; k++) {
        res->seeds[k] = 0;
        res->nodes_per_core[k] = 0;
    }
    res->error = run(base, res);
    return res->error;
}

int main(void)
{
    return rrt_example(RRT_EXAMPLE_BASE, &rrt_example_result) == RRT_OK ? 0 : 1;
}

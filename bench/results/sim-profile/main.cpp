#include "Vtop.h"
#include "verilated.h"
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include SEEDS_H
int main(int argc, char** argv) {
    VerilatedContext* ctx = new VerilatedContext;
    ctx->commandArgs(argc, argv);
    Vtop* t = new Vtop{ctx};
    long ncyc = argc > 1 ? atol(argv[1]) : 100000;
    t->clk = 0; t->rst = 1; t->start = 0; t->target = 10000; t->r_addr = 0;
    SET_SEEDS(t);
    for (int i = 0; i < 4; i++) { t->clk = 0; t->eval(); t->clk = 1; t->eval(); }
    t->rst = 0;
    for (int i = 0; i < 2; i++) { t->clk = 0; t->eval(); t->clk = 1; t->eval(); }
    t->start = 1; t->clk = 0; t->eval(); t->clk = 1; t->eval(); t->start = 0;
    auto t0 = std::chrono::steady_clock::now();
    long c = 0;
    for (; c < ncyc; c++) {
        t->clk = 0; t->eval(); t->clk = 1; t->eval();
        if (t->done) break;
    }
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    printf("cycles %ld wall %.3f s -> %.0f cycles/s done=%d count=%u hwcycles=%u\n", c, s, c / s, t->done, t->count, t->cycles);
    t->final(); delete t; delete ctx; return 0;
}

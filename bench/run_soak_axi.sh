#!/usr/bin/env bash
# The AXI4-Lite soak (issue 14): 10^5 random accesses from cocotbext-axi's AxiLiteMaster to the
# accelerator's slave in Verilator, with pause generators (idle and backpressure) on all five
# channels, unmapped, misaligned, partial and refused-while-busy accesses, every response and
# read value checked against the register model (hybrid_rrt.sim.tb_axi_traffic) and a watchdog
# on every access; exit 1 on any mismatch.
set -euo pipefail
out=${1:-bench/results/soak}
hybrid-rrt bench soak-axi --transactions 100000 --seed 1 --sim verilator --out "$out"

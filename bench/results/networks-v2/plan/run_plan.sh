#!/usr/bin/env bash
# The planner on the measured models (run from the repository root):
#   bench/results/networks-v2/plan/run_plan.sh > bench/results/networks-v2/plan/plan-runs.txt 2>&1
# Fits (plan --fit) each data set, then runs plan --n 64 for several budgets on each model set.
set -u
cd "$(dirname "$0")"
x() { echo "\$ $*"; "$@"; echo "(rc $?)"; echo; }
python3 -c "
from hybrid_rrt.planning import paper_measurements
import csv
w = csv.writer(open('paper-table-map1-differential.csv', 'w', newline=''), lineterminator='\n')
w.writerow(['arch', 'n', 'speedup', 'power'])
for r in paper_measurements(1, 'differential'):
    w.writerow(list(r))
"
python3 make_netv2_rows.py > measurements-netv2.csv
python3 make_netv2_rows.py --no-comb64 > measurements-netv2-no-comb64.csv
x hybrid-rrt plan --fit ../../networks/measurements.csv --out fitted-networks-v1.json
x hybrid-rrt plan --fit measurements-netv2.csv --out fitted-netv2.json
x hybrid-rrt plan --fit measurements-netv2-no-comb64.csv --out fitted-netv2-no-comb64.json
x hybrid-rrt plan --fit paper-table-map1-differential.csv --out fitted-paper-table.json
x hybrid-rrt plan --fit ../../paper-table/summary.csv
for models in paper fitted-networks-v1.json fitted-netv2-no-comb64.json fitted-netv2.json fitted-paper-table.json; do
  for b in 2.2 2.5 3 17 25 40; do
    x hybrid-rrt plan --n 64 --power-budget "$b" --models "$models"
  done
done
x python3 jm.py

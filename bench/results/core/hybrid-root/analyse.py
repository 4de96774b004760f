"""Print the probes of one instrumented run (README beside this file):

    python3 analyse.py stats-base.json run-base.json

the records per cycle at the tree's root and per F block, the cores' stall cycles, the FIFO
levels and 250-cycle bins. The second file gives the combinatorial cores; the F-block grouping
(16 consecutive hierarchical cores) is that of ``tree_shape(44)`` at radix 16."""

import json
import sys


def main(stats_file, run_file):
    d = json.load(open(stats_file))
    comb = set(json.load(open(run_file))["combinatorial_cores"])
    cyc = d["cyc"]
    hier = [k for k in range(len(d["valid"])) if k not in comb]

    def total(key):
        return sum(b[key] for b in d["bins"])

    def mean_stall(cores):
        return sum(d["stall"][k] for k in cores) / len(cores)

    print("cycles sampled", cyc)
    fires = total("root_fire")
    print(f"root: {fires} records, {fires / cyc:.3f} per cycle, empty {total('root_empty')}")
    print("total writes", total("writes"))
    for name, cores in (("combinatorial", sorted(comb)), ("hierarchical", hier)):
        f = sum(d["fire"][k] for k in cores)
        print(
            f"{name} cores: {f} records, {f / cyc:.3f} per cycle, one per "
            f"{cyc * len(cores) / max(1, f):.1f} cycles each, mean stall {mean_stall(cores):.0f}"
        )
    for i in range(0, len(hier), 16):
        g = hier[i : i + 16]
        f = sum(d["fire"][k] for k in g)
        print(
            f" F block {i // 16}: {len(g)} cores, {f / cyc:.3f} per cycle, "
            f"stall {mean_stall(g):.0f}"
        )
    print("FIFO level mean", [round(x, 2) for x in d["lev_mean"][:4]])
    print("FIFO full", d["lev_full"][:4], "empty", d["lev_empty"][:4])
    print("bins of 250 cycles: first cycle, root records / cycle, writes / cycle")
    for i, b in enumerate(d["bins"]):
        print(i * 250, round(b["root_fire"] / 250, 3), round(b["writes"] / 250, 3))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

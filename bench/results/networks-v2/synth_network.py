"""The write network of a system alone, synthesised with Yosys (the ``network`` block of
``hybrid-rrt resources``, without the cores): one JSON line on stdout.

python3 bench/results/networks-v2/synth_network.py ARCH N [M|auto|-] [RADIX]

Scenario as run_networks_v2.sh: map1, differential drive, 10,000 nodes (seed 1). RADIX is the
hierarchical tree's POLL fan-in (default: the design's, 4; 2 for the paper's binary tree).
Results are cached by hybrid-rrt's synthesis cache (the Verilog's hash), like ``resources``."""

import json
import sys
import time

from hybrid_rrt.gateware.hierarchy import DEFAULT_RADIX
from hybrid_rrt.gateware.system import RrtSystem
from hybrid_rrt.scenario import Scenario
from hybrid_rrt.synth import synthesize

arch, n = sys.argv[1], int(sys.argv[2])
m = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] != "-" else None
radix = int(sys.argv[4]) if len(sys.argv) > 4 else DEFAULT_RADIX
if m not in (None, "auto"):
    m = int(m)
plan = Scenario(map="map1", kinematics="differential", n=n, nodes=10000).plan()
system = RrtSystem(plan, arch=arch, radix=radix, **({"m": m} if arch == "hybrid" else {}))
net = system.network
tree = net.tree
t0 = time.time()
r = synthesize(net, "network").as_dict()
r.pop("cells", None)
out = {
    "arch": arch,
    "n": n,
    "m": len(system.comb_cores),
    "radix": radix,
    "record_bits": system.record_layout.size,
    "ports": net.ports,
    "tree_inputs": len(net.hier),
    "tree_polls": tree.polls if tree else 0,
    "tree_fifos": tree.fifos if tree else 0,
    "seconds": round(time.time() - t0, 1),
    "network": r,
}
print(json.dumps(out))

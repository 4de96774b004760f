python3 bench/results/networks-v2/synth_network.py hierarchical 32 - 4

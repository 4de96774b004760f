python3 bench/results/networks-v2/synth_network.py hybrid 64 32 4

python3 bench/results/networks-v2/synth_network.py hybrid 32 8 4

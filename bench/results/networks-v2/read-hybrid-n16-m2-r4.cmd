python3 bench/results/networks-v2/synth_network.py hybrid 16 2 4

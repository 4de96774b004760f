python3 bench/results/networks-v2/synth_network.py combinatorial 16 - 4

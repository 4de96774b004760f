(cd $(git worktree of 4cca2f5) && python3 synth_network_before.py hybrid 4 2)  # synth_network.py without the radix argument, run on the commit before tree v2

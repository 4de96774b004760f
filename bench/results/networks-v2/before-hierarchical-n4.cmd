(cd $(git worktree of 4cca2f5) && python3 synth_network_before.py hierarchical 4 -)  # synth_network.py without the radix argument, run on the commit before tree v2

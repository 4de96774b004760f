"""Amaranth gateware of the accelerator: the RRT core's blocks, the write networks, the tops."""

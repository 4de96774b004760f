"""Benchmarks: cycle-accurate measurements in simulation, resources, and the paper's table."""

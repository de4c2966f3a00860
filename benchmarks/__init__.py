"""Benchmark scenes and the driver that builds, runs and measures mfmsph on them."""

"""Benchmarks: the emulator and llvmpipe drawing the same scenes in one process (python -m benchmarks)."""

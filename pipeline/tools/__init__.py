"""Tools around the emulator: the reference OpenGL context (reference), scene files (scene), the
side-by-side comparison (compare) and the differential fuzzer (fuzz), run as `python -m pipeline ...`."""

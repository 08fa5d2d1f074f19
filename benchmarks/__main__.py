"""python -m benchmarks [--repeat N]: time every scene on the emulator and on llvmpipe, interleaved,
in this process, and print a table (and whether the frames are byte-identical)."""
import argparse
import os
import platform
import time

import numpy as np
from tqdm import tqdm

import pipeline
from pipeline import reference

from .scenes import SCENES


def best_time(frame, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        image = frame()
        times.append(time.perf_counter() - start)
    return min(times) * 1000, image


def main():
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    reference_ctx = reference.create_context()
    rows = []
    for name, make in tqdm(SCENES.items(), desc="benchmarks", unit="scene"):
        start = time.perf_counter()
        emulator_frame, triangles = make(pipeline.create_context())
        emulator_frame()
        first_frame = time.perf_counter() - start
        with reference_ctx:
            reference_frame, _ = make(reference_ctx)
            reference_frame()
        emulator_ms, emulator_image = best_time(emulator_frame, args.repeat)
        with reference_ctx:
            reference_ms, reference_image = best_time(reference_frame, args.repeat)
        rows.append((name, triangles, emulator_ms, reference_ms, first_frame,
                     np.array_equal(np.frombuffer(emulator_image, np.uint8), np.frombuffer(reference_image, np.uint8))))
    print(f"\nmachine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"reference: {reference_ctx.info['GL_RENDERER']}")
    print(f"{'scene':50s} {'triangles':>10s} {'emulator ms':>12s} {'llvmpipe ms':>12s} {'ratio':>6s} "
          f"{'first frame s':>14s} identical")
    for name, triangles, emulator_ms, reference_ms, first_frame, identical in rows:
        print(f"{name:50s} {triangles:10d} {emulator_ms:12.1f} {reference_ms:12.1f} "
              f"{emulator_ms / reference_ms:6.2f} {first_frame:14.2f} {identical}")


if __name__ == "__main__":
    main()

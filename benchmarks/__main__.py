"""python -m benchmarks: the emulator and llvmpipe drawing the same scenes, interleaved, in one process.

Prints a table: scene, triangles, pixels, emulator and llvmpipe milliseconds per frame (best of --repeat),
their ratio, throughput, the emulator's first frame from a cold and a warm compile cache (each in a fresh
process), and its peak memory. --stages adds the emulator's per-stage breakdown, --json FILE writes the
numbers, --plot FILE.png draws time against triangles and pixels for both pipelines.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

REPO = Path(__file__).resolve().parent.parent

# One scene's first frame in a fresh process: its time from creating the context, and the peak memory.
STARTUP_PROBE = """
import json, resource, sys, time
start = time.perf_counter()
import pipeline
from benchmarks.scenes import SCENES
frame, _, _ = SCENES[sys.argv[1]](pipeline.create_context())
frame()
first = time.perf_counter() - start
frame()
print(json.dumps({"first_frame": first, "peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def startup(name, cache):
    env = dict(os.environ, PIPELINE_CACHE_DIR=str(cache / "kernels"), NUMBA_CACHE_DIR=str(cache / "numba"))
    out = subprocess.run([sys.executable, "-c", STARTUP_PROBE, name], cwd=REPO, env=env, capture_output=True,
                         text=True, check=True, timeout=900)
    return json.loads(out.stdout.strip().splitlines()[-1])


def best_time(frame, repeat):
    times = []
    image = None
    for _ in range(repeat):
        start = time.perf_counter()
        image = frame()
        times.append(time.perf_counter() - start)
    return min(times) * 1000, image


def machine():
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        model = platform.processor() or platform.machine()
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.machine()}"


def stage_breakdown(scene):
    """One frame's milliseconds per stage, on a context that compiles the stage-timing loop variants."""
    import pipeline
    from pipeline.draw import STAGES
    ctx = pipeline.create_context(stage_timing=True)
    frame, _, _ = scene(ctx)
    frame()  # compiles or loads the variants
    ctx.stage_times.clear()
    frame()
    return {stage: ctx.stage_times.get(stage, 0.0) * 1000 for stage in STAGES}


def run(args):
    import pipeline
    from pipeline.tools import reference

    from .scenes import SCENES
    names = [n for n in SCENES if not args.only or any(o in n for o in args.only)]
    reference_ctx = reference.create_context()
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        for name in tqdm(names, desc="benchmarks", unit="scene"):
            row = {"scene": name}
            if not args.no_startup:
                cold = startup(name, Path(cache) / name.split(":")[0].replace(" ", "_"))
                warm = startup(name, Path(cache) / name.split(":")[0].replace(" ", "_"))
                row.update(first_frame_cold_s=cold["first_frame"], first_frame_warm_s=warm["first_frame"],
                           peak_mib=warm["peak_mib"])
            emulator_frame, triangles, pixels = SCENES[name](pipeline.create_context())
            emulator_frame()
            with reference_ctx:
                reference_frame, _, _ = SCENES[name](reference_ctx)
                reference_frame()
            emulator_ms = reference_ms = float("inf")
            for _ in range(args.repeat):  # interleaved, so both see the same machine
                t, emulator_image = best_time(emulator_frame, 1)
                emulator_ms = min(emulator_ms, t)
                with reference_ctx:
                    t, reference_image = best_time(reference_frame, 1)
                reference_ms = min(reference_ms, t)
            row.update(triangles=triangles, pixels=pixels, emulator_ms=emulator_ms, llvmpipe_ms=reference_ms,
                       ratio=emulator_ms / reference_ms, mtri_per_s=triangles / emulator_ms / 1000,
                       mpix_per_s=pixels / emulator_ms / 1000,
                       identical=bool(np.array_equal(np.frombuffer(emulator_image, np.uint8),
                                                     np.frombuffer(reference_image, np.uint8))))
            if args.stages:
                row["stages_ms"] = stage_breakdown(SCENES[name])
            rows.append(row)
    return {"machine": machine(), "llvmpipe": reference_ctx.info["GL_RENDERER"],
            "threads": pipeline.threads(), "rows": rows,
            "geometric_mean_ratio": float(np.exp(np.mean([np.log(r["ratio"]) for r in rows])))}


def print_table(result, stages):
    print(f"\nmachine: {result['machine']}\nreference: {result['llvmpipe']} (its default threads); "
          f"emulator threads: {result['threads']}")
    header = (f"{'scene':50s} {'triangles':>10s} {'pixels':>9s} {'emu ms':>8s} {'llvmpipe ms':>11s} {'ratio':>6s} "
              f"{'Mtri/s':>7s} {'Mpix/s':>7s} {'cold s':>7s} {'warm s':>7s} {'peak MiB':>8s}  same")
    print(header)
    for r in result["rows"]:
        startup_cells = (f"{r['first_frame_cold_s']:7.2f} {r['first_frame_warm_s']:7.2f} {r['peak_mib']:8.0f}"
                         if "peak_mib" in r else f"{'':7s} {'':7s} {'':8s}")
        print(f"{r['scene']:50s} {r['triangles']:10d} {r['pixels']:9d} {r['emulator_ms']:8.1f} "
              f"{r['llvmpipe_ms']:11.1f} {r['ratio']:6.2f} {r['mtri_per_s']:7.1f} {r['mpix_per_s']:7.1f} "
              f"{startup_cells}  {'yes' if r['identical'] else 'NO'}")
    print(f"geometric mean of the ratios: {result['geometric_mean_ratio']:.2f}")
    if stages:
        from pipeline.draw import STAGES
        print("\nemulator per stage, ms (one frame, the fused raster loop stopped after each stage):")
        print(f"{'scene':50s} " + " ".join(f"{s:>9s}" for s in STAGES))
        for r in result["rows"]:
            print(f"{r['scene']:50s} " + " ".join(f"{r['stages_ms'][s]:9.1f}" for s in STAGES))


def plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = result["rows"]
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for axis, key, label in ((axes[0], "triangles", "triangles per frame"), (axes[1], "pixels", "pixels per frame")):
        for pipeline_key, name, marker in (("emulator_ms", "emulator", "o"), ("llvmpipe_ms", "llvmpipe", "s")):
            axis.scatter([r[key] for r in rows], [r[pipeline_key] for r in rows], label=name, marker=marker)
        for r in rows:
            axis.annotate(r["scene"].split(":")[0], (r[key], r["emulator_ms"]), fontsize=7,
                          xytext=(4, 2), textcoords="offset points")
        axis.set_xscale("log")
        axis.set_yscale("log")
        axis.set_xlabel(label)
        axis.set_ylabel("ms per frame")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend()
    figure.suptitle(f"emulator vs llvmpipe: {result['machine']}", fontsize=9)
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5, help="frames timed per scene and pipeline (best kept)")
    parser.add_argument("--stages", action="store_true", help="also time the emulator's stages")
    parser.add_argument("--json", metavar="FILE", help="write the numbers as JSON")
    parser.add_argument("--plot", metavar="FILE.png", help="plot time against triangles and pixels")
    parser.add_argument("--no-startup", action="store_true", help="skip the cold/warm first-frame and memory runs")
    parser.add_argument("--only", nargs="*", help="run only the scenes whose names contain one of these")
    args = parser.parse_args(argv)
    result = run(args)
    print_table(result, args.stages)
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2))
    if args.plot:
        plot(result, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())

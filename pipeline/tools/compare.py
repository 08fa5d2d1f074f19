"""`python -m pipeline compare`: draw a scene on the emulator and on Mesa
llvmpipe, and say how far apart the two images are.

Images are uint8 (H, W, 4) arrays, bottom row first (as ``fbo.read`` gives
them); every (x, y) reported is in GL window coordinates (y = 0 is the
bottom row). The PNGs written are flipped so that they look upright.

Coverage: a pixel is *covered* in an image when its RGBA bytes differ from
the scene's ``BACKGROUND`` (default (0, 0, 0, 0), i.e. what the scene cleared
to). A *coverage mismatch* is a pixel covered in one image and not in the
other. (A fragment that writes exactly the background colour counts as not
covered; scenes that care pick a background their shaders never produce.)

Exit codes: 0 identical, 1 different, 2 error.
"""

from __future__ import annotations

import json
import sys
import traceback
from pathlib import Path

import numpy as np

from pipeline.tools.scene import background_of, load_scene, render_both

DEFAULT_OUT = "compare_output"
COVERAGE_COLOUR = (255, 0, 255)  # magenta

# Colour ramp for the diff heatmap, indexed by max channel difference 1..255
# on a log2 scale, so a 1-LSB difference is already visible (dark blue).
_RAMP_STOPS = np.array([0.0, 2.0, 4.0, 6.0, 8.0])  # log2(d): d = 1, 4, 16, 64, 256
_RAMP_COLOURS = np.array(
    [
        (0, 0, 160),  # 1 LSB: dark blue
        (0, 160, 255),  # 4: light blue
        (0, 220, 0),  # 16: green
        (255, 220, 0),  # 64: yellow
        (255, 0, 0),  # 255: red
    ],
    dtype=np.float64,
)


def _check_pair(emulator: np.ndarray, reference: np.ndarray):
    emulator = np.asarray(emulator)
    reference = np.asarray(reference)
    for name, arr in (("emulator", emulator), ("reference", reference)):
        if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 4:
            raise ValueError(f"{name} image must be uint8 (H, W, 4), got {arr.dtype} {arr.shape}")
    if emulator.shape != reference.shape:
        raise ValueError(f"image sizes differ: emulator {emulator.shape[1]}x{emulator.shape[0]}, "
                         f"reference {reference.shape[1]}x{reference.shape[0]}")
    return emulator, reference


def _coverage(img: np.ndarray, background) -> np.ndarray:
    return np.any(img != np.asarray(background, dtype=np.uint8), axis=2)


def compare_images(emulator, reference, background=(0, 0, 0, 0)) -> dict:
    """Compare two uint8 (H, W, 4) images (bottom row first).

    Returns a JSON-able dict: width, height, pixels, identical,
    equal_pixels, equal_fraction, within_1_pixels, within_1_fraction
    (max channel difference <= 1), coverage_mismatches, emulator_only and
    reference_only (covered in one image only), max_diff (largest channel
    difference) and, when max_diff > 0, max_diff_at = {x, y, emulator,
    reference} for the first pixel (lowest y, then x) reaching it.
    """
    emulator, reference = _check_pair(emulator, reference)
    height, width = emulator.shape[:2]
    pixels = width * height
    diff = np.abs(emulator.astype(np.int16) - reference.astype(np.int16)).max(axis=2)
    cov_e = _coverage(emulator, background)
    cov_r = _coverage(reference, background)
    equal = int(np.count_nonzero(diff == 0))
    within_1 = int(np.count_nonzero(diff <= 1))
    max_diff = int(diff.max()) if pixels else 0
    out = {
        "width": int(width),
        "height": int(height),
        "pixels": int(pixels),
        "background": [int(v) for v in background],
        "identical": equal == pixels,
        "equal_pixels": equal,
        "equal_fraction": equal / pixels if pixels else 1.0,
        "within_1_pixels": within_1,
        "within_1_fraction": within_1 / pixels if pixels else 1.0,
        "coverage_mismatches": int(np.count_nonzero(cov_e != cov_r)),
        "emulator_only": int(np.count_nonzero(cov_e & ~cov_r)),
        "reference_only": int(np.count_nonzero(cov_r & ~cov_e)),
        "max_diff": max_diff,
        "max_diff_at": None,
    }
    if max_diff > 0:
        y, x = (int(v) for v in np.argwhere(diff == max_diff)[0])
        out["max_diff_at"] = {
            "x": x,
            "y": y,
            "emulator": [int(v) for v in emulator[y, x]],
            "reference": [int(v) for v in reference[y, x]],
        }
    return out


def diff_image(emulator, reference, background=(0, 0, 0, 0)) -> np.ndarray:
    """Heatmap, uint8 (H, W, 3), bottom row first: black where the bytes are
    identical, a blue-green-yellow-red ramp by max channel difference (log
    scale) elsewhere, magenta where coverage differs."""
    emulator, reference = _check_pair(emulator, reference)
    diff = np.abs(emulator.astype(np.int16) - reference.astype(np.int16)).max(axis=2)
    out = np.zeros(diff.shape + (3,), dtype=np.uint8)
    nz = diff > 0
    if nz.any():
        t = np.log2(diff[nz].astype(np.float64))
        for c in range(3):
            out[..., c][nz] = np.round(np.interp(t, _RAMP_STOPS, _RAMP_COLOURS[:, c])).astype(np.uint8)
    cov_mismatch = _coverage(emulator, background) != _coverage(reference, background)
    out[cov_mismatch] = COVERAGE_COLOUR
    return out


def _save_png(arr: np.ndarray, path: Path) -> None:
    from PIL import Image

    mode = "RGBA" if arr.shape[2] == 4 else "RGB"
    Image.fromarray(np.ascontiguousarray(np.flipud(arr)), mode).save(path)


LEGEND_HEIGHT = 18
LEGEND_WIDTH = 300


def with_legend(heatmap: np.ndarray) -> np.ndarray:
    """The heatmap (bottom row first) upright, above a strip saying what its colours mean: a swatch per
    difference 1, 4, 16, 64, 255 of the ramp, and magenta for coverage; uint8 (H + LEGEND_HEIGHT, max(W,
    LEGEND_WIDTH), 3), top row first."""
    from PIL import Image, ImageDraw

    height, width = heatmap.shape[:2]
    canvas = Image.new("RGB", (max(width, LEGEND_WIDTH), height + LEGEND_HEIGHT), (0, 0, 0))
    canvas.paste(Image.fromarray(np.ascontiguousarray(np.flipud(heatmap)), "RGB"), (0, 0))
    draw = ImageDraw.Draw(canvas)
    x, top = 2, height + 3
    for label, colour in [(str(d), tuple(int(c) for c in _RAMP_COLOURS[k])) for k, d in enumerate((1, 4, 16, 64, 255))] \
            + [("coverage", COVERAGE_COLOUR)]:
        draw.rectangle([x, top, x + 11, top + 11], fill=colour)
        draw.text((x + 14, top), label, fill=(255, 255, 255))
        x += 14 + 7 * len(label) + 8
    return np.asarray(canvas)


def write_pngs(name: str, emulator, reference, out_dir, background=(0, 0, 0, 0)) -> dict:
    """Write NAME_emulator.png, NAME_opengl.png, NAME_diff.png (upright; the heatmap above its legend)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {
        "emulator": out_dir / f"{name}_emulator.png",
        "opengl": out_dir / f"{name}_opengl.png",
        "diff": out_dir / f"{name}_diff.png",
    }
    _save_png(np.asarray(emulator), paths["emulator"])
    _save_png(np.asarray(reference), paths["opengl"])
    from PIL import Image

    Image.fromarray(with_legend(diff_image(emulator, reference, background)), "RGB").save(paths["diff"])
    return {k: str(v) for k, v in paths.items()}


def compare_scene(path, out_dir=DEFAULT_OUT) -> dict:
    """Load, render both ways, compare, write the PNGs. Returns the report."""
    path = Path(path)
    module = load_scene(path)
    background = background_of(module)
    emulator, reference = render_both(module)
    report = {"scene": path.stem, "path": str(path)}
    report.update(compare_images(emulator, reference, background))
    report["images"] = write_pngs(path.stem, emulator, reference, out_dir, background)
    return report


def _pct(f: float) -> str:
    return f"{100.0 * f:.3f}%"


def format_report(r: dict) -> str:
    lines = [
        f"scene:               {r['scene']} ({r['path']})",
        f"pixels:              {r['pixels']} ({r['width']}x{r['height']})",
        f"coverage mismatches: {r['coverage_mismatches']}"
        f" (emulator only {r['emulator_only']}, opengl only {r['reference_only']})",
        f"exactly equal:       {_pct(r['equal_fraction'])} ({r['equal_pixels']}/{r['pixels']})",
        f"within 1 LSB:        {_pct(r['within_1_fraction'])} ({r['within_1_pixels']}/{r['pixels']})",
    ]
    at = r["max_diff_at"]
    if at is None:
        lines.append("largest difference:  0")
    else:
        lines.append(
            f"largest difference:  {r['max_diff']} at (x={at['x']}, y={at['y']}):"
            f" emulator {tuple(at['emulator'])}, opengl {tuple(at['reference'])}"
        )
    lines.append(f"result:              {'IDENTICAL' if r['identical'] else 'DIFFERENT'}")
    lines.append(f"images:              {', '.join(r['images'].values())}")
    return "\n".join(lines)


def _error(msg: str, exc: BaseException | None = None, tb: bool = False) -> int:
    if tb and exc is not None:
        traceback.print_exception(exc)
    print(f"pipeline compare: error: {msg}", file=sys.stderr)
    return 2


def _describe(exc: BaseException) -> str:
    return str(exc) if isinstance(exc, (FileNotFoundError, ValueError, RuntimeError)) and str(exc) \
        else f"{type(exc).__name__}: {exc}"


def _run_one(args) -> int:
    try:
        report = compare_scene(args.scene, args.out)
        if args.explain and not report["identical"]:
            from pipeline.tools import mismatch
            report["explain"] = mismatch.explain_scene(args.scene, args.out)
    except Exception as exc:
        return _error(_describe(exc), exc, args.traceback)
    if args.json:
        print(json.dumps(report))
    else:
        print(format_report(report))
        if "explain" in report:
            from pipeline.tools import mismatch
            print(mismatch.format_summary(report["explain"]))
    return 0 if report["identical"] else 1


def _run_all(args) -> int:
    folder = Path(args.all)
    if not folder.is_dir():
        return _error(f"not a folder: {folder}")
    scenes = sorted(p for p in folder.glob("*.py") if not p.name.startswith("_"))
    if not scenes:
        return _error(f"no scene files (*.py) in {folder}")
    rows, worst = [], 0
    for path in scenes:
        try:
            r = compare_scene(path, args.out)
            rows.append(r)
            worst = max(worst, 0 if r["identical"] else 1)
        except Exception as exc:
            if args.traceback:
                traceback.print_exception(exc)
            rows.append({"scene": path.stem, "path": str(path), "error": _describe(exc)})
            worst = 2
    if args.json:
        print(json.dumps({"scenes": rows, "exit": worst}))
        return worst
    w = max(len("scene"), *(len(r["scene"]) for r in rows))
    print(f"{'scene':<{w}}  {'result':<9}  {'equal':>8}  {'within1':>8}  {'coverage':>8}  {'maxdiff':>7}")
    for r in rows:
        if "error" in r:
            print(f"{r['scene']:<{w}}  {'ERROR':<9}  {r['error'].splitlines()[0]}")
        else:
            print(f"{r['scene']:<{w}}  {'IDENTICAL' if r['identical'] else 'DIFFERENT':<9}  "
                  f"{_pct(r['equal_fraction']):>8}  {_pct(r['within_1_fraction']):>8}  "
                  f"{r['coverage_mismatches']:>8}  {r['max_diff']:>7}")
    for r in rows:
        if "error" in r:
            print(f"\n{r['scene']}: {r['error']}", file=sys.stderr)
    return worst


def configure_parser(p) -> None:
    p.description = "Draw a scene on the emulator and on Mesa llvmpipe and compare the pixels."
    p.epilog = "exit status: 0 identical, 1 different, 2 error"
    p.add_argument("scene", nargs="?", help="scene file (a .py defining render(ctx))")
    p.add_argument("--all", metavar="DIR", help="compare every *.py scene in DIR and print a table")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                   help=f"where the PNGs go (default {DEFAULT_OUT}/)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--explain", action="store_true",
                   help="classify each differing pixel and find where colour differences start "
                        "(pipeline/tools/mismatch.py; writes OUT/SCENE_explain.json)")
    p.add_argument("--traceback", action="store_true", help="print the full traceback of errors")


def run(args) -> int:
    if (args.scene is None) == (args.all is None):
        return _error("give either one SCENE.py or --all DIR")
    return _run_all(args) if args.all is not None else _run_one(args)

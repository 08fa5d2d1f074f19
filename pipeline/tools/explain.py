"""`python -m pipeline explain SCENE.py X Y`: why pixel (X, Y) of a scene has its colour.

Draws the scene on the emulator with pixel history on (pipeline/history.py) and lists, in draw order, every
fragment that reached pixel (X, Y) (GL window coordinates, y = 0 the bottom row) of the framebuffer the scene
returns: its draw and primitive, its depth and the depth test's verdict, whether the shader discarded it, the
colour the shader wrote (before blending) and the varyings it received, then the triangle's window-space
vertices and the pixel centre's barycentrics. Then the pixel's final bytes.

With --json it prints exactly one JSON object:
  {"pixel": [x, y], "final": [r, g, b, a], "fragments": [{"draw": int, "primitive": int, "depth": float,
   "depth_test": "passed" | "failed" | "off", "discarded": bool, "color": [4 floats] (null if discarded),
   "inputs": {...}, ...}]}
(each fragment also has "instance", "outputs", "vertices" and, into a multisampled framebuffer, "samples").
--all includes the fragments of draws into other framebuffers (a shadow map's, a pass rendered to texture).

Exit codes: 0 done, 2 error.
"""
from __future__ import annotations

import json
import sys
import traceback

import numpy as np

import pipeline
from pipeline.tools.scene import framebuffer_to_array, load_scene


def drawn_recording(scene, pixels):
    """The scene module drawn on an emulator context recording `pixels`: (the context, what render returned,
    the framebuffer it returned or None for an image)."""
    ctx = pipeline.create_context(history=pixels)
    result = scene.render(ctx)
    return ctx, result, result if hasattr(result, "read") else None


def explain_pixel(scene_path, x, y, every_framebuffer=False):
    """The JSON-able report of pixel (x, y): {"pixel", "final", "fragments", "other_fragments"} (the count of
    fragments drawn into other framebuffers and left out, 0 with every_framebuffer)."""
    ctx, result, framebuffer = drawn_recording(load_scene(scene_path), [(x, y)])
    image = framebuffer_to_array(result)
    height, width = image.shape[:2]
    if not (0 <= x < width and 0 <= y < height):
        raise ValueError(f"pixel ({x}, {y}) is outside the scene's {width}x{height} image")
    everything = ctx.pixel_history(x, y)
    shown = everything if every_framebuffer or framebuffer is None else ctx.pixel_history(x, y, framebuffer)
    fragments = [{key: value for key, value in f.items() if key != "framebuffer"} for f in shown]
    return {"pixel": [x, y], "final": [int(v) for v in image[y, x]], "fragments": fragments,
            "other_fragments": len(everything) - len(shown)}


def barycentrics(vertices, x, y):
    """The pixel centre's screen-space barycentrics in the triangle `vertices` ([x, y, z, 1/w] each), and the
    perspective-correct ones (weighted by 1/w); None for a point or a line (no area)."""
    (x0, y0, _, q0), (x1, y1, _, q1), (x2, y2, _, q2) = vertices
    px, py = x + 0.5, y + 0.5
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if area == 0:
        return None
    b0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) / area
    b1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) / area
    screen = (b0, b1, 1.0 - b0 - b1)
    weighted = [b * q for b, q in zip(screen, (q0, q1, q2))]
    total = sum(weighted)
    return screen, tuple(w / total for w in weighted) if total else screen


def _numbers(values):
    return "(" + ", ".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in values) + ")"


def format_report(report):
    x, y = report["pixel"]
    fragments = report["fragments"]
    lines = [f"pixel ({x}, {y}): {len(fragments)} fragment{'s' if len(fragments) != 1 else ''}"]
    if fragments:
        header = f"{'#':>3}  {'draw':>4}  {'prim':>5}  {'inst':>4}  {'depth':>10}  {'depth test':<10}  {'shader':<9}  colour"
        lines += ["", header, "-" * len(header)]
        for i, f in enumerate(fragments):
            outcome = "discarded" if f["discarded"] else "wrote"
            colour = _numbers(f["color"]) if f["color"] is not None else "-"
            lines.append(f"{i:>3}  {f['draw']:>4}  {f['primitive']:>5}  {f['instance']:>4}  {f['depth']:>10.7f}  "
                         f"{f['depth_test']:<10}  {outcome:<9}  {colour}")
        for i, f in enumerate(fragments):
            lines += ["", f"fragment {i} (draw {f['draw']}, primitive {f['primitive']}):"]
            for name, values in f["inputs"].items():
                lines.append(f"  input  {name} = {_numbers(values)}")
            for k, vertex in enumerate(f["vertices"]):
                lines.append(f"  vertex {k}: window {_numbers(vertex[:3])}, 1/w {vertex[3]:.6g}")
            weights = barycentrics(f["vertices"], x, y)
            if weights is not None:
                lines.append(f"  barycentrics at the pixel centre: screen {_numbers(weights[0])}, "
                             f"perspective {_numbers(weights[1])}")
            if "samples" in f:
                lines.append(f"  samples covered {f['samples']['covered']}, through the depth test "
                             f"{f['samples']['passed']}")
    if report["other_fragments"]:
        lines += ["", f"({report['other_fragments']} more fragments at this pixel were drawn into other "
                      "framebuffers; --all shows them)"]
    lines += ["", f"final bytes: {_numbers(report['final'])}"]
    return "\n".join(lines)


def configure_parser(p) -> None:
    p.epilog = "exit status: 0 done, 2 error"
    p.add_argument("scene", help="scene file (a .py defining render(ctx))")
    p.add_argument("x", type=int, help="pixel column (0 = left)")
    p.add_argument("y", type=int, help="pixel row, GL window coordinates (0 = bottom)")
    p.add_argument("--json", action="store_true", help="print exactly one JSON object")
    p.add_argument("--all", action="store_true", help="include draws into other framebuffers")
    p.add_argument("--traceback", action="store_true", help="print the full traceback of errors")


def run(args) -> int:
    try:
        report = explain_pixel(args.scene, args.x, args.y, args.all)
    except Exception as exc:
        if args.traceback:
            traceback.print_exception(exc)
        message = str(exc) if str(exc) else type(exc).__name__
        print(f"pipeline explain: error: {message}", file=sys.stderr)
        return 2
    if args.json:
        report = {key: value for key, value in report.items() if key != "other_fragments"}
        print(json.dumps(report))
    else:
        print(format_report(report))
    return 0

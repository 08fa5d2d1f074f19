"""Where two pipelines part: `python -m pipeline compare SCENE.py --explain`.

Every pixel whose bytes differ is put in one class, from the emulator's pixel history of it
(pipeline/history.py) and the two images:
- coverage: one side covered it (bytes other than the background) and the other did not. Said: which side,
  the triangle (draw, primitive) and which of its edges passes nearest the pixel centre, and how near. For a
  pixel only OpenGL covered, the triangle is looked for among the emulator's fragments at the 8 neighbours.
- depth: both covered it, and OpenGL's bytes are those of another fragment the emulator had there (one it
  rejected, or overwrote): which fragment won on which side, and their depths.
- colour: the rest; the size of the difference (the largest channel difference).

For colour differences it finds the first stage where the pipelines part: the scene is drawn again on
OpenGL, once per input component of the fragments the emulator kept, with the fragment shader of each such
draw replaced by one that runs the original (its discards too) and then writes the 32 bits of that input
component as the four bytes of its colour output (RGBA8 holds them exactly; blending off), and the bits are
compared with the inputs the emulator interpolated: "inputs differ: v_uv.x by 1 ulp" (the vertex stage or
interpolation), or "inputs identical: the fragment shader's arithmetic differs". This needs the scene's
framebuffer to be RGBA8 with one sample and the shaders' GLSL (as scene files give it).

The report (JSON) goes to OUT/SCENE_explain.json; the summary is printed."""
from __future__ import annotations

import contextlib
import gc
import json
import re
from pathlib import Path

import numpy as np

from pipeline.tools import explain
from pipeline.tools import scene as scenes

MAX_EXPLAINED = 2000   # pixels explained one by one; beyond, an evenly spaced subset of them
NEIGHBOURS = [(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dx or dy]


def explain_scene(path, out_dir):
    """Draw the scene on both pipelines, classify each differing pixel, find where colour differences start;
    returns the report (also written as OUT/SCENE_explain.json)."""
    path = Path(path)
    module = scenes.load_scene(path)
    background = np.asarray(scenes.background_of(module), np.uint8)
    emulator, reference = scenes.render_both(module)
    differing = [(int(x), int(y)) for y, x in np.argwhere((emulator != reference).any(axis=2))]
    chosen = differing if len(differing) <= MAX_EXPLAINED else \
        [differing[int(i)] for i in np.linspace(0, len(differing) - 1, MAX_EXPLAINED)]
    covered_e, covered_r = ((image != background).any(axis=2) for image in (emulator, reference))
    height, width = emulator.shape[:2]
    watched = set(chosen)
    for x, y in chosen:
        if covered_r[y, x] and not covered_e[y, x]:
            watched.update((x + dx, y + dy) for dx, dy in NEIGHBOURS if 0 <= x + dx < width and 0 <= y + dy < height)
    history, framebuffer = _emulator_history(module, sorted(watched))
    pixels = []
    for x, y in chosen:
        entry = {"x": x, "y": y, "emulator": emulator[y, x].tolist(), "reference": reference[y, x].tolist()}
        fragments = history(x, y)
        winner = _winner(fragments)
        if covered_e[y, x] != covered_r[y, x]:
            entry.update(_coverage(x, y, covered_e[y, x], fragments, winner, history))
        else:
            rival = _fragment_with_bytes(fragments, reference[y, x], winner)
            if rival is not None and winner is not None:
                entry.update({"class": "depth", "emulator_kept": _who(winner), "opengl_kept": _who(rival),
                              "detail": f"the emulator kept {_named(winner)}, OpenGL's bytes are {_named(rival)}'s"})
            else:
                entry.update({"class": "colour",
                              "difference": int(np.abs(emulator[y, x].astype(int) - reference[y, x]).max()),
                              "emulator_kept": _who(winner)})
        entry["_winner"] = winner
        pixels.append(entry)
    colour = [p for p in pixels if p["class"] == "colour"]
    stage_problem = _stage_finding_problem(framebuffer) if colour else None
    if colour and stage_problem is None:
        _find_stages(module, colour)
    for p in colour:
        if "stage" not in p:
            p["stage"] = "not checked: " + (stage_problem or "the emulator kept no fragment here")
    for p in pixels:
        del p["_winner"]
    report = {"scene": path.stem, "path": str(path), "differing_pixels": len(differing),
              "explained_pixels": len(pixels), "classes": _counts(p["class"] for p in pixels),
              "stages": _counts(p["stage"].split(":")[0] for p in colour), "pixels": pixels}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    report["report"] = str(out_dir / f"{path.stem}_explain.json")
    Path(report["report"]).write_text(json.dumps(report, indent=1))
    return report


def _emulator_history(module, watched):
    """The scene drawn on the emulator recording `watched`: (fragments of (x, y) into the scene's framebuffer,
    that framebuffer or None)."""
    ctx, _, framebuffer = explain.drawn_recording(module, watched)
    watched = set(watched)
    return (lambda x, y: ctx.pixel_history(x, y, framebuffer) if (x, y) in watched else []), framebuffer


def _winner(fragments):
    """The last fragment through the depth test and not discarded: the one whose colour the pixel shows."""
    kept = [f for f in fragments if f["depth_test"] != "failed" and not f["discarded"]]
    return kept[-1] if kept else None


def _who(fragment):
    return None if fragment is None else {"draw": fragment["draw"], "primitive": fragment["primitive"],
                                          "instance": fragment["instance"], "depth": fragment["depth"]}


def _named(fragment):
    return f"draw {fragment['draw']} primitive {fragment['primitive']} (depth {fragment['depth']:.7g})"


def _unorm8(colour):
    return [int(np.floor(min(max(c, 0.0), 1.0) * 255.0 + 0.5)) for c in colour]


def _fragment_with_bytes(fragments, target, winner):
    """A fragment other than the winner whose colour, as RGBA8 bytes, is `target`."""
    for f in reversed(fragments):
        if f is not winner and f["color"] is not None and _unorm8(f["color"]) == list(target):
            return f
    return None


def _nearest_edge(fragment, x, y):
    """(the edge's window-space ends, its distance in pixels from the pixel centre): the nearest edge of the
    fragment's triangle."""
    corners = [np.array(v[:2], np.float64) for v in fragment["vertices"]]
    centre = np.array([x + 0.5, y + 0.5])
    best = None
    for i, j in ((0, 1), (1, 2), (2, 0)):
        edge = corners[j] - corners[i]
        squared = float(edge @ edge)
        if squared == 0:
            continue
        t = min(max(float((centre - corners[i]) @ edge) / squared, 0.0), 1.0)
        distance = float(np.hypot(*(centre - corners[i] - t * edge)))
        if best is None or distance < best[1]:
            best = (f"({corners[i][0]:.6g}, {corners[i][1]:.6g})-({corners[j][0]:.6g}, {corners[j][1]:.6g})", distance)
    return best or ("(a point)", float(np.hypot(*(centre - corners[0]))))


def _coverage(x, y, emulator_covered, fragments, winner, history):
    if emulator_covered:
        if winner is None:
            return {"class": "coverage", "covered_by": "emulator",
                    "detail": "covered on the emulator only, by a fragment its history does not show"}
        edge, distance = _nearest_edge(winner, x, y)
        return {"class": "coverage", "covered_by": "emulator", "triangle": _who(winner), "edge": edge,
                "edge_distance": distance,
                "detail": f"covered on the emulator only, by {_named(winner)}; its edge {edge} passes "
                          f"{distance:.4g} px from the pixel centre"}
    if fragments:
        verdicts = sorted({"failed the depth test" if f["depth_test"] == "failed" else "discarded" for f in fragments})
        return {"class": "coverage", "covered_by": "opengl",
                "detail": f"covered on OpenGL only; the emulator's {len(fragments)} fragments here {' or '.join(verdicts)}"}
    candidates = []
    for dx, dy in NEIGHBOURS:
        for f in history(x + dx, y + dy):
            candidates.append((_nearest_edge(f, x, y)[1], f, (x + dx, y + dy)))
    if not candidates:
        return {"class": "coverage", "covered_by": "opengl",
                "detail": "covered on OpenGL only; no emulator fragment reached it or its neighbours"}
    distance, f, neighbour = min(candidates, key=lambda c: c[0])
    edge, _ = _nearest_edge(f, x, y)
    return {"class": "coverage", "covered_by": "opengl", "triangle": _who(f), "edge": edge, "edge_distance": distance,
            "detail": f"covered on OpenGL only; nearest emulator triangle: {_named(f)} (it covers {neighbour}), "
                      f"its edge {edge} passes {distance:.4g} px from the pixel centre"}


def _stage_finding_problem(framebuffer):
    if framebuffer is None:
        return "the scene returns an image, not a framebuffer"
    if framebuffer.samples:
        return "the framebuffer is multisampled (its resolve mixes the bits)"
    attachment = framebuffer.color_attachments[0] if framebuffer.color_attachments else None
    if attachment is None or attachment.components != 4 or attachment.dtype != "f1":
        return "the framebuffer's first attachment is not RGBA8"
    return None


def _find_stages(module, colour_pixels):
    """Set each colour pixel's "stage", comparing the emulator's inputs with OpenGL's, drawn as bits."""
    wanted = sorted({(name, c) for p in colour_pixels if p["_winner"] is not None
                     for name, values in p["_winner"]["inputs"].items() for c in range(len(values))})
    draws = {p["_winner"]["draw"] for p in colour_pixels if p["_winner"] is not None}
    opengl_bits = {(name, component): _draw_input_bits(module, draws, name, component) for name, component in wanted}
    for p in colour_pixels:
        winner = p["_winner"]
        if winner is None:
            continue
        p["stage"] = _first_difference(winner, opengl_bits, p["x"], p["y"])


def _first_difference(winner, opengl_bits, x, y):
    """The stage verdict of pixel (x, y): the first of the winner's input components whose bits differ from
    OpenGL's, or that all of them (those OpenGL's shader has) are identical."""
    compared = total = 0
    for name, values in winner["inputs"].items():
        for c, value in enumerate(values):
            total += 1
            image = opengl_bits[(name, c)]
            if image is None:       # no program of the draws concerned has this input on OpenGL
                continue
            compared += 1
            theirs = int(image[y, x, 0]) | int(image[y, x, 1]) << 8 | int(image[y, x, 2]) << 16 | \
                int(image[y, x, 3]) << 24
            ours = int(np.float32(value).view(np.uint32)) if isinstance(value, float) else int(value) & 0xFFFFFFFF
            if ours != theirs:
                field = name + ("." + "xyzw"[c] if 1 < len(values) <= 4 else f"[{c}]" if len(values) > 1 else "")
                return (f"inputs differ: {field} by {_ulps(ours, theirs, isinstance(value, float))} "
                        f"(emulator {ours:#010x}, OpenGL {theirs:#010x})")
    if total == 0:
        return "inputs identical: the fragment shader's arithmetic differs (it has no inputs)"
    if compared == 0:
        return "not checked: OpenGL's fragment shader has none of the inputs the emulator's received"
    unseen = "" if compared == total else f" ({total - compared} of {total} components not on OpenGL)"
    return f"inputs identical: the fragment shader's arithmetic differs{unseen}"


def _ulps(a, b, is_float):
    if not is_float:
        return f"{abs(np.int32(np.uint32(a)) - np.int32(np.uint32(b)))}"
    ordered = [(bits ^ 0x7FFFFFFF) - 0x80000000 if bits & 0x80000000 else bits for bits in (a, b)]
    n = abs(ordered[0] - ordered[1])
    return f"{n} ulp" if n == 1 else f"{n} ulps"


def _counts(items):
    counts = {}
    for item in items:
        counts[item] = counts.get(item, 0) + 1
    return counts


# -- OpenGL drawing the bits of one input component

_OUTPUT = re.compile(r"^\s*(?:layout\s*\(\s*location\s*=\s*(\d+)\s*\)\s*)?out\s+(\w+)\s+(\w+)\s*;", re.M)
_MAIN = re.compile(r"\bvoid\s+main\s*\(\s*(?:void)?\s*\)")


def input_bits_shader(source, name, component):
    """The fragment shader `source` (GLSL) made to run as before, then write the 32 bits of input `name`'s
    component `component` as its location-0 vec4 output's four bytes (bits 0-7 in red); None if it has no such
    input or no vec4 output at location 0."""
    declaration = re.search(rf"^\s*(?:(?:flat|smooth|noperspective)\s+)*in\s+(\w+)\s+{re.escape(name)}\s*;", source,
                            re.M)
    outputs = [(int(m.group(1) or 0), m.group(2), m.group(3)) for m in _OUTPUT.finditer(source)]
    first = next((o for o in outputs if o[0] == 0), None)
    if declaration is None or first is None or first[1] != "vec4" or not _MAIN.search(source):
        return None
    kind = declaration.group(1)
    if kind in ("float", "int", "uint"):
        element = name
    elif kind[-1] in "234" and kind[:-1] in ("vec", "ivec", "uvec"):
        element = f"{name}[{component}]"
    elif kind.startswith("mat"):
        rows = int(kind[-1])
        element = f"{name}[{component // rows}][{component % rows}]"
    else:
        return None
    bits = f"floatBitsToUint({element})" if kind in ("float",) or kind.startswith(("vec", "mat")) else f"uint({element})"
    original = "original_main"
    while re.search(rf"\b{original}\b", source):
        original += "_"
    return (_MAIN.sub(f"void {original}()", source, count=1) +
            f"\nvoid main() {{\n    {original}();\n    uint bits = {bits};\n"
            f"    {first[2]} = vec4(float(bits & 255u), float((bits >> 8) & 255u), float((bits >> 16) & 255u), "
            f"float(bits >> 24)) / 255.0;\n}}\n")


def _draw_input_bits(module, draws, name, component):
    """OpenGL's image of the scene with draws `draws` writing input `name`'s component bits (None if none of
    their programs has that input)."""
    import moderngl

    sources = {}           # id(program) -> (program, vertex source, fragment source)
    twins = {}             # (id(program)) -> the bits-writing twin program, or None
    counter = [0, False]   # draws so far; whether some draw wrote bits
    blending = [False]
    program, render = moderngl.Context.program, moderngl.VertexArray.render
    enable, disable, enable_only = moderngl.Context.enable, moderngl.Context.disable, moderngl.Context.enable_only

    def recorded_program(self, *args, **kwargs):
        made = program(self, *args, **kwargs)
        vertex = kwargs.get("vertex_shader", args[0] if args else None)
        fragment = kwargs.get("fragment_shader", args[1] if len(args) > 1 else None)
        sources[id(made)] = (made, vertex, fragment)
        return made

    def tracked(original, how):
        def setter(self, flags):
            blending[0] = how(blending[0], bool(flags & moderngl.BLEND))
            return original(self, flags)
        return setter

    def bits_render(self, *args, **kwargs):
        draw = counter[0]
        counter[0] += 1
        twin = _twin(self, draw) if draw in draws else None
        if twin is None:
            return render(self, *args, **kwargs)
        counter[1] = True
        if blending[0]:
            disable(self.ctx, moderngl.BLEND)
        try:
            return render(twin, *args, **kwargs)
        finally:
            if blending[0]:
                enable(self.ctx, moderngl.BLEND)

    def _twin(vao, draw):
        key = id(vao.program)
        if key not in twins:
            entry = sources.get(key)
            shader = input_bits_shader(entry[2], name, component) if entry and isinstance(entry[2], str) else None
            twins[key] = None if shader is None else program(vao.ctx, vertex_shader=entry[1], fragment_shader=shader)
        twin_program = twins[key]
        if twin_program is None:
            return None
        for member in vao.program:
            uniform = vao.program[member]
            if isinstance(uniform, moderngl.Uniform):
                with contextlib.suppress(KeyError):
                    twin_program[member].write(uniform.read())
        twin = vao.ctx._vertex_array(twin_program, vao._content, vao._index_buffer, vao._index_element_size)
        twin.vertices, twin.instances, twin.mode = vao.vertices, vao.instances, vao.mode
        return twin

    moderngl.Context.program, moderngl.VertexArray.render = recorded_program, bits_render
    moderngl.Context.enable = tracked(enable, lambda on, blend: on or blend)
    moderngl.Context.disable = tracked(disable, lambda on, blend: on and not blend)
    moderngl.Context.enable_only = tracked(enable_only, lambda on, blend: blend)
    try:
        ctx = scenes._reference_context()
        with ctx:
            image = scenes.framebuffer_to_array(module.render(ctx))
            gc.collect()
    finally:
        moderngl.Context.program, moderngl.VertexArray.render = program, render
        moderngl.Context.enable, moderngl.Context.disable, moderngl.Context.enable_only = enable, disable, enable_only
    return image if counter[1] else None


def format_summary(report):
    lines = [f"explained {report['explained_pixels']} of {report['differing_pixels']} differing pixels"]
    for name, count in sorted(report["classes"].items()):
        lines.append(f"  {name:<9} {count}")
    for name, count in sorted(report["stages"].items()):
        lines.append(f"  colour: {name:<17} {count}")
    for p in report["pixels"][:12]:
        detail = p.get("detail") or (f"difference {p['difference']}; {p['stage']}" if p["class"] == "colour" else "")
        lines.append(f"  ({p['x']}, {p['y']}) {p['class']}: {detail}")
    if len(report["pixels"]) > 12:
        lines.append(f"  ... ({len(report['pixels']) - 12} more in the report)")
    lines.append(f"report: {report['report']}")
    return "\n".join(lines)

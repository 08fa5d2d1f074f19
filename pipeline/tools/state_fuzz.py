"""`python -m pipeline fuzz-states --cases N --seed S`: differential fuzzing of the fixed-function state.

Each case is a framebuffer of 1 to 4 colour attachments of random formats (renderbuffers or ctx.texture, 1 to 4
components of f1 f2 f4 u1 u2 u4 i1 i2 i4) and maybe a depth renderbuffer, drawn with a generated fragment shader
that has one named output per attachment of the attachment's kind (vecN for f*, ivecN for i*, uvecN for u*; N
1 to 4, mostly the attachment's components), and 1 to 5 draws of triangles, strips and fans (positions as
`python -m pipeline fuzz` makes them), points, lines, line strips and loops, with random per-vertex colours (in
[0, 1], wider, or special: huge, negative, infinite, NaN, denormal) and integers (small, any, or the formats'
limits), each draw with its own random state: blending (2 or 4 factors, 1 or 2 equations), depth test, function
and mask, face culling and winding, a colour mask per attachment, fbo.scissor, ctx.polygon_offset,
ctx.provoking_vertex, ctx.depth_clamp_range, a viewport, ctx.point_size, ctx.line_width, ctx.wireframe,
ctx.multisample, a uniform scale of the colours (infinities make NaNs), flat or smooth colours, and maybe an
fbo.clear (with a random colour, and a viewport= box) under that state before it. Some framebuffers of float
formats are multisampled (samples 1, 2 or 4: all 4x) and resolved by ctx.copy_framebuffer into 1x ones before
they are read. Every attachment is read back as fbo.read(components=C, attachment=i, dtype=its dtype) and the
depth as fbo.read(attachment=-1, dtype='f4'), and compared with llvmpipe's byte for byte (f2 and f4 by their
bits, any NaN equal to any NaN).

The emulator compiles a fragment loop per layout of attachment formats (seconds each), so by default a
campaign draws its layouts from a pool of --layouts layouts (seeded by the seed alone); --layouts 0 makes a
fresh layout for every case. Case i of seed S is the same whatever --cases is.

A case the emulator refuses (pipeline.Error) is counted as refused, with its message. A case that differs is
drawn again by llvmpipe in a fresh process (llvmpipe stops flushing denormals in a rasterizer thread after some
draws, for the rest of the process: see Renderers); if that agrees with the emulator it is counted as differing
from this process's llvmpipe only. Otherwise it is shrunk (fewer draws and triangles, simpler state, fewer
attachments, plainer values) while it keeps differing in the same buffer, and written to --out as a scene whose
image is that buffer's bytes (`python -m pipeline compare FILE`). The table at the end counts identical,
differing (by buffer and by the state left in the minimal case), refused (by message) and failing cases.
Exit codes: 0 no difference, 1 differences or failures, 2 error.
"""
from __future__ import annotations

import json
import traceback
from collections import Counter
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from ..api import constants as gl
from .fuzz import DEPTH_FUNCS, as_triangle_list, random_vertices
from .fuzz import MODES as TRIANGLE_MODES

DTYPES = ("f1", "f2", "f4", "u1", "u2", "u4", "i1", "i2", "i4")
NUMPY_DTYPES = {"f1": np.uint8, "f2": np.float16, "f4": np.float32, "u1": np.uint8, "u2": np.uint16,
                "u4": np.uint32, "i1": np.int8, "i2": np.int16, "i4": np.int32}
KIND_TYPES = {"f": ("float", "vec"), "i": ("int", "ivec"), "u": ("uint", "uvec")}
# blend factors: moderngl's ten, and GL's SRC_ALPHA_SATURATE (a source factor) and constant factors
FACTORS = ("ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "DST_ALPHA",
           "ONE_MINUS_DST_ALPHA", "DST_COLOR", "ONE_MINUS_DST_COLOR")
EXTRA_FACTORS = ("CONSTANT_COLOR", "ONE_MINUS_CONSTANT_COLOR", "CONSTANT_ALPHA", "ONE_MINUS_CONSTANT_ALPHA")
EQUATIONS = ("FUNC_ADD", "FUNC_SUBTRACT", "FUNC_REVERSE_SUBTRACT", "MIN", "MAX")
CULL_FACES = ("back", "front", "front_and_back")
SPECIAL_FLOATS = (0.0, -0.0, 1.0, -1.0, 0.5, 1 / 255, 127.5 / 255, 2.0, 255.0, -255.0, 65504.0, 65520.0, 70000.0,
                  1e10, -1e10, 3.4e38, float("inf"), float("-inf"), float("nan"), float("nan"), 1e-40, -1e-8, 6e-8)
SCALES = (1.0, -1.0, 0.0, 2.0, 0.5, 255.0, 65504.0, 1e5, 1e30, float("inf"), float("-inf"), 1e-30)
SPECIAL_INTS = (-2 ** 31, 2 ** 31 - 1, 0, -1, 1, 127, 128, -128, -129, 255, 256, 32767, 32768, -32768, -32769, 65535,
                65536)
SPECIAL_UINTS = (0, 1, 127, 128, 255, 256, 32767, 32768, 65535, 65536, 2 ** 31 - 1, 2 ** 31, 2 ** 32 - 1)
OFFSET_FACTORS = (0.0, 1.0, -1.0, 2.5, -4.0, 100.0, 1e6)
OFFSET_UNITS = (0.0, 1.0, -1.0, 3.0, -10.0, 1000.0, 1e7)
DEPTH_RANGES = (0.0, 1.0, 0.25, 0.5, 0.75, 0.1, 0.9)
COLUMNS = 16   # a vertex row: x y z w, r g b a, 4 ints, 4 uints (all as float64, which holds them exactly)
POINTS_AND_LINES = {"points": gl.POINTS, "lines": gl.LINES, "line_strip": gl.LINE_STRIP, "line_loop": gl.LINE_LOOP}
MODES = {**TRIANGLE_MODES, **POINTS_AND_LINES}
POINT_SIZES = (1.0, 2.0, 3.0, 4.5, 7.0, 16.0, 0.5)
LINE_WIDTHS = (1.0, 2.0, 3.0, 4.6, 0.4, 9.0)


# ---------------------------------------------------------------- cases

@dataclass
class Attachment:
    dtype: str
    components: int
    texture: bool = False       # ctx.texture, else ctx.renderbuffer
    output: int = 4             # the components of the shader's output for it

    @property
    def kind(self):
        return self.dtype[0]

    @property
    def label(self):
        return f"{self.components}x{self.dtype}"


@dataclass
class Draw:
    vertices: list                       # COLUMNS numbers a row
    mode: str = "triangles"
    indices: list | None = None
    scale: tuple = (1.0, 1.0, 1.0, 1.0)  # the float outputs: colour * scale
    use_flat: bool = False               # the flat colour (from the provoking vertex) instead of the smooth one
    ioffset: tuple = (0, 0, 0, 0)        # added to the int outputs (wrapping)
    uoffset: tuple = (0, 0, 0, 0)
    blend: tuple | None = None           # None: BLEND off; else 2 or 4 factor names
    blend_equation: tuple = ("FUNC_ADD",)
    depth_test: bool = False
    depth_func: str = "<"
    depth_mask: bool = True
    cull_face: str | None = None         # None: CULL_FACE off
    front_face: str = "ccw"
    color_mask: list | None = None       # None: all on; else (r, g, b, a) per attachment
    scissor: tuple | None = None
    polygon_offset: tuple = (0.0, 0.0)
    provoking_vertex: str = "last"
    depth_clamp_range: tuple | None = None
    viewport: tuple | None = None        # None: the whole framebuffer
    clear: tuple | None = None           # (r, g, b, a, depth): fbo.clear under the draw's state, before it
    clear_viewport: tuple | None = None  # the clear's viewport=
    point_size: float = 1.0
    line_width: float = 1.0
    wireframe: bool = False
    multisample: bool = True             # ctx.multisample (acts on a multisampled framebuffer only)


DRAW_DEFAULTS = {name: f.default for name, f in Draw.__dataclass_fields__.items() if name != "vertices"}


@dataclass
class Case:
    size: tuple
    attachments: list
    depth: bool
    draws: list = field(default_factory=list)
    background: tuple = (0.0, 0.0, 0.0, 0.0, 1.0)   # the first clear: (r, g, b, a, depth)
    samples: int = 0                                 # of every attachment: 0, or 1, 2, 4 (all 4x on llvmpipe)

    @property
    def signature(self):
        """The outputs' kinds and sizes: which shader pair draws the case."""
        return tuple((a.kind, a.output) for a in self.attachments)

    @property
    def multisampled(self):
        return self.samples != 0

    def describe(self):
        formats = ", ".join(f"{a.label} {'texture' if a.texture else 'renderbuffer'}"
                            + (f" (output {a.output})" if a.output != a.components else "")
                            for a in self.attachments)
        return (f"{self.size[0]}x{self.size[1]}{f' {self.samples} samples' if self.samples else ''}, {formats}"
                f"{', depth' if self.depth else ''}; {len(self.draws)} "
                f"draw(s), {sum(len(d.vertices) for d in self.draws)} vertices")

    def to_json(self):
        return json.dumps(asdict(self))

    @staticmethod
    def from_json(text):
        data = json.loads(text)

        def tuples(value):
            return tuple(tuples(v) for v in value) if isinstance(value, list) else value
        draws = []
        for d in data["draws"]:
            d = {k: (v if k in ("vertices", "indices") else tuples(v)) for k, v in d.items()}
            if d["color_mask"] is not None:
                d["color_mask"] = list(d["color_mask"])
            draws.append(Draw(**d))
        return Case(tuple(data["size"]), [Attachment(**a) for a in data["attachments"]], data["depth"], draws,
                    tuple(data["background"]), data.get("samples", 0))


def features(case):
    """The non-default state a case uses, by name (its minimal form says what a difference needs)."""
    found = {f"samples={case.samples}"} if case.samples else set()
    for draw in case.draws:
        for name, default in DRAW_DEFAULTS.items():
            if name not in ("indices", "clear_viewport") and getattr(draw, name) != default:
                found.add(name if name != "mode" else draw.mode)
        if draw.indices:
            found.add("indexed")
        if draw.clear_viewport is not None:
            found.add("clear(viewport=)")
    return sorted(found)


def _floats(rng, shape):
    kind = rng.choice(["unit", "wide", "special"], p=[0.45, 0.25, 0.3])
    if kind == "unit":
        return rng.random(shape)
    if kind == "wide":
        return rng.uniform(-2.0, 3.0, shape)
    values = rng.random(shape)
    special = rng.random(shape) < 0.5
    values[special] = rng.choice(SPECIAL_FLOATS, shape)[special]
    return values


def _integers(rng, count, signed):
    small = rng.integers(-300, 301, count) if signed else rng.integers(0, 301, count)
    full = rng.integers(-2 ** 31, 2 ** 31, count) if signed else rng.integers(0, 2 ** 32, count)
    special = rng.choice(SPECIAL_INTS if signed else SPECIAL_UINTS, count)
    return np.choose(rng.choice(3, count, p=[0.4, 0.3, 0.3]), [small, full, special])


def _box(rng, size):
    """(x, y, width, height), partly outside the framebuffer at times, sometimes empty."""
    width, height = (int(rng.integers(0, 2 * side + 1)) for side in size)
    return (int(rng.integers(-size[0], size[0])), int(rng.integers(-size[1], size[1])), width, height)


def _pick(rng, choices):
    return choices[int(rng.integers(len(choices)))]


def random_layout(rng):
    """1 to 4 colour attachments of any format; some layouts of float formats only (which can be multisampled)."""
    count = int(rng.choice([1, 2, 3, 4], p=[0.35, 0.3, 0.2, 0.15]))
    floats_only = rng.random() < 0.4
    attachments = []
    for _ in range(count):
        dtype = _pick(rng, DTYPES[:3] if floats_only or rng.random() < 0.5 else DTYPES[3:])
        components = 4 if rng.random() < 0.4 else int(rng.integers(1, 5))
        output = components if rng.random() < 0.6 else int(rng.integers(1, 5))
        attachments.append(Attachment(dtype, components, bool(rng.random() < 0.3), output))
    return attachments


def layout_pool(seed, size):
    return [random_layout(np.random.default_rng([seed, k, 7])) for k in range(size)]


def random_draw(rng, case):
    size = case.size
    count = int(rng.integers(3, 25))
    rows = np.zeros((count, COLUMNS))
    rows[:, :4] = random_vertices(rng, count, size)[:, :4]
    rows[:, 4:8] = _floats(rng, (count, 4))
    for column in range(4):
        rows[:, 8 + column] = _integers(rng, count, True)
        rows[:, 12 + column] = _integers(rng, count, False)
    draw = Draw(vertices=rows.tolist(), mode=_pick(rng, list(TRIANGLE_MODES) if rng.random() < 0.7 else
                                                   list(POINTS_AND_LINES)))
    if rng.random() < 0.3:
        draw.indices = rng.integers(0, count, int(rng.integers(3, 30))).tolist()
    if rng.random() < 0.3:
        draw.scale = tuple(float(_pick(rng, SCALES)) for _ in range(4))
    draw.use_flat = bool(rng.random() < 0.3)
    if rng.random() < 0.2:
        draw.ioffset = tuple(int(v) for v in _integers(rng, 4, True))
        draw.uoffset = tuple(int(v) for v in _integers(rng, 4, False))
    if rng.random() < 0.5:
        names = FACTORS + EXTRA_FACTORS if rng.random() < 0.15 else FACTORS
        factors = [_pick(rng, names + ("SRC_ALPHA_SATURATE",)) if k % 2 == 0 else _pick(rng, names)
                   for k in range(2 if rng.random() < 0.6 else 4)]
        draw.blend = tuple(factors)
        draw.blend_equation = tuple(_pick(rng, EQUATIONS) for _ in range(1 if rng.random() < 0.6 else 2))
    draw.depth_test = bool(rng.random() < (0.6 if case.depth else 0.2))
    draw.depth_func = _pick(rng, DEPTH_FUNCS)
    draw.depth_mask = bool(rng.random() < 0.8)
    if rng.random() < 0.5:
        draw.cull_face = _pick(rng, CULL_FACES)
    draw.front_face = _pick(rng, ("ccw", "cw"))
    if rng.random() < 0.3:
        draw.color_mask = [tuple(bool(b) for b in (rng.random(4) < 0.5)) if rng.random() < 0.6 else (True,) * 4
                           for _ in case.attachments]
    if rng.random() < 0.3:
        draw.scissor = _box(rng, size)
    if rng.random() < 0.25:
        draw.polygon_offset = (float(_pick(rng, OFFSET_FACTORS)), float(_pick(rng, OFFSET_UNITS)))
    draw.provoking_vertex = _pick(rng, ("first", "last"))
    if rng.random() < 0.25:
        draw.depth_clamp_range = tuple(float(_pick(rng, DEPTH_RANGES)) if rng.random() < 0.6 else
                                       float(rng.uniform(-0.5, 1.5)) for _ in range(2))
    if rng.random() < 0.3:
        draw.viewport = _box(rng, size)
        draw.viewport = draw.viewport[:2] + (max(draw.viewport[2], 1), max(draw.viewport[3], 1))
    draw.point_size = float(_pick(rng, POINT_SIZES))
    draw.line_width = float(_pick(rng, LINE_WIDTHS))
    draw.wireframe = bool(rng.random() < 0.1)
    # llvmpipe draws points, lines and wireframes into 4x with rules of their own (refused): there, with
    # GL_MULTISAMPLE off
    lines = draw.mode in POINTS_AND_LINES or draw.wireframe
    draw.multisample = not (case.multisampled and lines) and bool(rng.random() < 0.8)
    if rng.random() < 0.3:
        colour = _floats(rng, 4)
        depth = float(rng.random()) if rng.random() < 0.8 else float(_pick(rng, (-1.0, 2.0, 0.0, 1.0, 0.5)))
        draw.clear = tuple(float(v) for v in colour) + (depth,)
        if rng.random() < 0.4:
            draw.clear_viewport = _box(rng, size)
    return draw


def random_case(seed, index, layouts=48):
    """Case `index` of `seed`; its attachments from the seed's pool of `layouts` layouts (0: its own)."""
    rng = np.random.default_rng([seed, index])
    size = (int(rng.integers(1, 9)), int(rng.integers(1, 9))) if rng.random() < 0.15 else \
        (int(rng.integers(8, 41)), int(rng.integers(8, 41)))
    attachments = layout_pool(seed, layouts)[int(rng.integers(layouts))] if layouts else random_layout(rng)
    case = Case(size, attachments, bool(rng.random() < 0.6))
    if all(a.kind == "f" for a in attachments) and rng.random() < 0.4:    # integer formats have no resolve
        case.samples = _pick(rng, (4, 4, 1, 2))
    if rng.random() < 0.5:
        case.background = tuple(float(v) for v in _floats(rng, 4)) + (float(rng.random()),)
    case.draws = [random_draw(rng, case) for _ in range(int(rng.integers(1, 6)))]
    return case


# ---------------------------------------------------------------- the shaders

def shader_source(signature):
    """The Python shader pair of a signature ((kind, components) per output): a vertex shader passing on the
    colour (smooth and flat) and the integers (flat) the outputs need, and a fragment shader writing output k
    from them, its components rotated by k."""
    kinds = {kind for kind, _ in signature}
    ins, outs, passed = ["in_pos: vec4"], {}, []
    if "f" in kinds:
        ins.append("in_color: vec4")
        outs.update(v_color="vec4", v_flat="flat(vec4)")
        passed += ["in_color", "in_color"]
    if "i" in kinds:
        ins.append("in_int: ivec4")
        outs["v_int"] = "flat(ivec4)"
        passed.append("in_int")
    if "u" in kinds:
        ins.append("in_uint: uvec4")
        outs["v_uint"] = "flat(uvec4)"
        passed.append("in_uint")
    annotation = ", ".join(f'"{name}": {kind}' for name, kind in outs.items())
    params, uniforms, body = [], [], []
    if "f" in kinds:
        params += ["v_color: vec4", "v_flat: vec4"]
        uniforms += ["scale: vec4", "use_flat: int"]
        body.append("    f = (v_flat if use_flat == 1 else v_color) * scale")
    if "i" in kinds:
        params.append("v_int: ivec4")
        uniforms.append("ioffset: ivec4")
        body.append("    i = v_int + ioffset")
    if "u" in kinds:
        params.append("v_uint: uvec4")
        uniforms.append("uoffset: uvec4")
        body.append("    u = v_uint + uoffset")
    results, returned = {}, []
    for k, (kind, components) in enumerate(signature):
        scalar, vector = KIND_TYPES[kind]
        results[f"out{k}"] = scalar if components == 1 else f"{vector}{components}"
        rotated = "xyzw"[k % 4:] + "xyzw"[:k % 4]
        returned.append(f"{kind}.{rotated[:components]}")
    fragment_annotation = ", ".join(f'"{name}": {kind}' for name, kind in results.items())
    name = signature_name(signature)
    return (f'"""The state fuzzer\'s shaders for outputs {name} (pipeline/tools/state_fuzz.py)."""\n'
            "from pipeline.glsl import *\n\n\n"
            f"def vertex({', '.join(ins)}) -> {{{annotation}}}:\n"
            f"    return {', '.join(['in_pos'] + passed)}\n\n\n"
            f"def fragment({', '.join(params)}, *, {', '.join(uniforms)}) -> {{{fragment_annotation}}}:\n"
            + "\n".join(body) + f"\n    return {', '.join(returned)}\n")


def signature_name(signature):
    return "_".join(f"{kind}{components}" for kind, components in signature)


def vertex_format(signature):
    """The vertex array's (format, attribute names): the columns the shaders do not read are skipped."""
    kinds = {kind for kind, _ in signature}
    parts, names = ["4f"], ["in_pos"]
    for kind, fmt, name in (("f", "4f", "in_color"), ("i", "4i", "in_int"), ("u", "4u", "in_uint")):
        if kind in kinds:
            parts.append(fmt)
            names.append(name)
        else:
            parts.append("16x")
    return " ".join(parts), names


def vertex_bytes(rows):
    rows = np.asarray(rows, np.float64).reshape(-1, COLUMNS)
    packed = np.empty((len(rows), COLUMNS), np.uint32)
    packed[:, :8] = rows[:, :8].astype(np.float32).view(np.uint32)
    packed[:, 8:12] = rows[:, 8:12].astype(np.int64).astype(np.int32).view(np.uint32)
    packed[:, 12:] = rows[:, 12:].astype(np.int64).astype(np.uint32)
    return packed.tobytes()


# ---------------------------------------------------------------- drawing a case

def _apply_state(ctx, fbo, case, draw):
    fbo.depth_mask = draw.depth_mask
    masks = draw.color_mask or [(True,) * 4] * len(case.attachments)
    fbo.color_mask = tuple(masks[0]) if len(masks) == 1 else tuple(tuple(m) for m in masks)
    fbo.scissor = draw.scissor
    fbo.use()                                   # moderngl applies the colour masks at use() (and clear())
    ctx.viewport = draw.viewport or (0, 0, *case.size)
    flags = (gl.BLEND if draw.blend else 0) | (gl.DEPTH_TEST if draw.depth_test else 0) | \
        (gl.CULL_FACE if draw.cull_face else 0)
    ctx.enable_only(flags)
    if draw.blend:
        ctx.blend_func = tuple(getattr(gl, name) for name in draw.blend)
        ctx.blend_equation = tuple(getattr(gl, name) for name in draw.blend_equation)
    ctx.depth_func = draw.depth_func
    if draw.cull_face:
        ctx.cull_face = draw.cull_face
    ctx.front_face = draw.front_face
    ctx.polygon_offset = draw.polygon_offset
    ctx.provoking_vertex = gl.FIRST_VERTEX_CONVENTION if draw.provoking_vertex == "first" else \
        gl.LAST_VERTEX_CONVENTION
    ctx.depth_clamp_range = draw.depth_clamp_range
    ctx.point_size, ctx.line_width, ctx.wireframe = draw.point_size, draw.line_width, draw.wireframe
    ctx.multisample = draw.multisample


def _set_uniforms(program, signature, draw):
    kinds = {kind for kind, _ in signature}
    if "f" in kinds:
        program["scale"].value = tuple(float(v) for v in draw.scale)
        program["use_flat"].value = int(draw.use_flat)
    if "i" in kinds:
        program["ioffset"].value = tuple(int(np.int64(v).astype(np.int32)) for v in draw.ioffset)
    if "u" in kinds:
        program["uoffset"].value = tuple(int(v) % 2 ** 32 for v in draw.uoffset)


def render_case(ctx, case, program):
    """Draws the case on either context with `program` (the pair of case.signature); returns the framebuffer, or
    a multisampled one's resolve."""
    fbo = _framebuffer(ctx, case, case.samples)
    fbo.use()
    r, g, b, a, z = case.background
    fbo.clear(r, g, b, a, depth=z)
    fmt, names = vertex_format(case.signature)
    for draw in case.draws:
        _apply_state(ctx, fbo, case, draw)
        if draw.clear is not None:
            r, g, b, a, z = draw.clear
            fbo.clear(r, g, b, a, depth=z, viewport=draw.clear_viewport)
        _set_uniforms(program, case.signature, draw)
        vbo = ctx.buffer(vertex_bytes(draw.vertices))
        ibo = ctx.buffer(np.asarray(draw.indices, np.int32).tobytes()) if draw.indices else None
        vao = ctx.vertex_array(program, [(vbo, fmt, *names)], index_buffer=ibo)
        vao.render(MODES[draw.mode])
    ctx.enable_only(gl.NOTHING)
    ctx.polygon_offset = (0.0, 0.0)
    ctx.depth_clamp_range = None
    ctx.provoking_vertex = gl.LAST_VERTEX_CONVENTION
    ctx.point_size, ctx.line_width, ctx.wireframe, ctx.multisample = 1.0, 1.0, False, True
    if not case.samples:
        return fbo
    fbo.scissor = None
    fbo.use()                                   # no scissor for the resolve (a blit obeys it)
    resolved = _framebuffer(ctx, case, 0)
    ctx.copy_framebuffer(resolved, fbo)
    return resolved


def _framebuffer(ctx, case, samples):
    size = tuple(case.size)
    colour = [ctx.texture(size, a.components, dtype=a.dtype, samples=samples) if a.texture else
              ctx.renderbuffer(size, a.components, dtype=a.dtype, samples=samples) for a in case.attachments]
    depth = ctx.depth_renderbuffer(size, samples=samples) if case.depth else None
    return ctx.framebuffer(color_attachments=colour, depth_attachment=depth)


def read_buffers(fbo, case):
    """Each colour attachment as (H, W, C) of its dtype, then the depth (H, W, 1) float32 if there is one."""
    width, height = case.size
    found = []
    for i, a in enumerate(case.attachments):
        data = fbo.read(components=a.components, attachment=i, dtype=a.dtype)
        found.append(np.frombuffer(data, NUMPY_DTYPES[a.dtype]).reshape(height, width, a.components).copy())
    if case.depth:
        data = fbo.read(attachment=-1, components=1, dtype="f4")
        found.append(np.frombuffer(data, np.float32).reshape(height, width, 1).copy())
    return found


def buffer_labels(case):
    return [f"colour {a.label}" for a in case.attachments] + (["depth"] if case.depth else [])


def differing(ours, theirs):
    """(H, W) where a pixel's channels differ: bits for floats, any NaN equal to any NaN."""
    if ours.dtype.kind == "f":
        bits = np.uint16 if ours.dtype == np.float16 else np.uint32
        differs = (ours.view(bits) != theirs.view(bits)) & ~(np.isnan(ours) & np.isnan(theirs))
    else:
        differs = ours != theirs
    return differs.any(axis=2)


@dataclass
class Outcome:
    status: str                      # identical, differ, refused, emulator error, OpenGL error
    message: str = ""
    labels: tuple = ()               # the buffers that differ (buffer_labels)
    where: str = ""

    @property
    def kind(self):
        """What a shrunk case must keep: the first differing buffer, or the failure."""
        if self.status == "differ":
            return self.labels[0]
        return f"{self.status}: {self.message.split(':')[0]}" if self.status != "identical" else None

    def matches(self, kind):
        if self.status == "differ":
            return kind in self.labels
        return self.kind == kind


def _value(array, y, x):
    return tuple(float(v) if array.dtype.kind == "f" else int(v) for v in array[y, x])


def describe_difference(case, ours, theirs):
    """The buffers that differ, each with how many pixels and its first differing pixel (GL coordinates)."""
    parts = []
    for i, (label, a, b) in enumerate(zip(buffer_labels(case), ours, theirs)):
        differs = differing(a, b)
        if differs.any():
            y, x = (int(v) for v in np.argwhere(differs)[0])
            name = "depth" if label == "depth" else f"attachment {i} ({label[7:]})"
            parts.append(f"{name}: {int(differs.sum())} pixel(s), first ({x}, {y}): emulator {_value(a, y, x)}, "
                         f"OpenGL {_value(b, y, x)}")
    return "; ".join(parts)


def shader_module(folder, signature):
    """The signature's shaders, written into folder/shaders and imported (the emulator reads their source)."""
    from .scene import load_module
    path = Path(folder) / "shaders" / f"state_fuzz_{signature_name(signature)}.py"
    path.parent.mkdir(parents=True, exist_ok=True)
    source = shader_source(signature)
    if not path.is_file() or path.read_text() != source:
        path.write_text(source)
    return load_module(path)


# llvmpipe's fragment code keeps denormals after some draws: one into a framebuffer with an f2 attachment whose
# fragments fail the depth test leaves DAZ/FTZ off in the rasterizer thread that drew it (the half-float path
# turns them off and the early depth-fail exit does not put them back), for every later draw that thread runs in
# the process. The emulator flushes, as llvmpipe does otherwise. So a difference is checked again against a
# fresh process's llvmpipe before it counts.
PROBE_VERTEX = """#version 330
in vec4 in_pos;
void main() { gl_Position = in_pos; }
"""
PROBE_FRAGMENT = """#version 330
uniform float tiny;
uniform float one;
out vec4 f_color;
void main() { f_color = vec4(tiny * one); }
"""


class Renderers:
    """The emulator and llvmpipe, with each signature's program compiled once on each."""

    def __init__(self, folder):
        import pipeline
        from . import reference
        self.folder = Path(folder)
        self.emulator = pipeline.create_context()
        self.reference = reference.create_context()
        reference.reset_state(self.reference)
        self.programs, self._probe = {}, None

    def program(self, ctx, signature):
        key = (id(ctx), signature)
        if key not in self.programs:
            from .scene import program_pair
            module = shader_module(self.folder, signature)
            self.programs[key] = program_pair(ctx, python=(module.vertex, module.fragment))
        return self.programs[key]

    def emulated(self, case):
        return read_buffers(render_case(self.emulator, case, self.program(self.emulator, case.signature)), case)

    def opengl(self, case):
        from . import reference
        with self.reference:
            reference.reset_state(self.reference)
            return read_buffers(render_case(self.reference, case, self.program(self.reference, case.signature)),
                                case)

    def draw(self, case):
        """(emulator's buffers, OpenGL's buffers); raises what either raises."""
        return self.emulated(case), self.opengl(case)

    def check(self, case, fresh=False):
        """The case's Outcome; with `fresh`, a difference is drawn again by llvmpipe in a new process, and is
        "llvmpipe leak" if that one agrees with the emulator."""
        import pipeline
        try:
            ours = self.emulated(case)
        except pipeline.Error as error:
            return Outcome("refused", str(error))
        except Exception as error:
            return Outcome("emulator error", f"{type(error).__name__}: {error}".splitlines()[0])
        try:
            theirs = self.opengl(case)
        except Exception as error:
            return Outcome("OpenGL error", f"{type(error).__name__}: {error}".splitlines()[0])
        labels = tuple(label for label, a, b in zip(buffer_labels(case), ours, theirs) if differing(a, b).any())
        if not labels:
            return Outcome("identical")
        where = describe_difference(case, ours, theirs)
        if fresh:
            again = opengl_in_fresh_process(case, self.folder)
            if not any(differing(a, b).any() for a, b in zip(ours, again)):
                return Outcome("llvmpipe leak", "identical to a fresh process's llvmpipe", labels, where)
        return Outcome("differ", labels=labels, where=where)

    def denormals_kept(self):
        """Whether this process's llvmpipe kept a denormal product in the fragment stage (see above; only when
        the thread that lost its DAZ/FTZ draws some of the probe's tiles)."""
        from . import reference
        with self.reference:
            reference.reset_state(self.reference)
            if self._probe is None:
                program = self.reference.program(vertex_shader=PROBE_VERTEX, fragment_shader=PROBE_FRAGMENT)
                program["tiny"].value, program["one"].value = 1e-40, 1.0
                quad = np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], np.float32)
                self._probe = self.reference.vertex_array(program, [(self.reference.buffer(quad.tobytes()), "4f",
                                                                     "in_pos")])
            fbo = self.reference.framebuffer([self.reference.renderbuffer((128, 128), 4, dtype="f4")])
            fbo.use()
            kept = False
            for _ in range(4):
                self._probe.render()
                kept |= bool(np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32).any())
            return kept


def opengl_in_fresh_process(case, folder):
    """llvmpipe's buffers for the case, drawn by a new Python process (`python -m pipeline.tools.state_fuzz`)."""
    import subprocess
    import sys
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path, out = folder / "recheck.json", folder / "recheck.npz"
    path.write_text(case.to_json())
    subprocess.run([sys.executable, "-m", "pipeline.tools.state_fuzz", str(path), str(out)], check=True,
                   capture_output=True, timeout=600)
    with np.load(out) as data:
        return [data[f"buffer{k}"] for k in range(len(data.files))]


def _opengl_main(case_path, out_path):
    """The fresh process: llvmpipe draws the case in CASE_PATH (JSON) and saves its buffers into OUT_PATH."""
    from . import reference
    from .scene import program_pair
    case = Case.from_json(Path(case_path).read_text())
    ctx = reference.create_context()
    reference.reset_state(ctx)
    module = shader_module(Path(case_path).parent, case.signature)
    buffers = read_buffers(render_case(ctx, case, program_pair(ctx, python=(module.vertex, module.fragment))), case)
    np.savez(out_path, **{f"buffer{k}": b for k, b in enumerate(buffers)})
    return 0


# ---------------------------------------------------------------- shrinking

def _without_attachment(case, k):
    draws = [replace(d, color_mask=None if d.color_mask is None else d.color_mask[:k] + d.color_mask[k + 1:])
             for d in case.draws]
    return replace(case, attachments=case.attachments[:k] + case.attachments[k + 1:], draws=draws)


def candidates(case):
    """Smaller or simpler variants of the case, the cheap ones first (those that change the shader or the
    layout of attachments compile a new fragment loop)."""
    for i in range(len(case.draws)):
        if len(case.draws) > 1:
            yield replace(case, draws=case.draws[:i] + case.draws[i + 1:])
    for i, draw in enumerate(case.draws):
        def with_draw(new, i=i):
            return replace(case, draws=case.draws[:i] + [new] + case.draws[i + 1:])
        if draw.mode in POINTS_AND_LINES:       # fewer vertices, whole lines kept
            step = 2 if draw.mode == "lines" else 1
            n = len(draw.vertices) // step
            for chunk in sorted({n // 2, n // 4, 1} - {0}, reverse=True):
                for start in range(0, n, chunk):
                    kept = draw.vertices[:start * step] + draw.vertices[(start + chunk) * step:]
                    if len(kept) >= step:
                        yield with_draw(replace(draw, vertices=kept, indices=None))
            continue
        if draw.mode != "triangles" or draw.indices:
            yield with_draw(as_triangle_list(draw, draw.provoking_vertex == "first"))
            continue
        n = len(draw.vertices) // 3
        for chunk in sorted({n // 2, n // 4, 1} - {0}, reverse=True):
            for start in range(0, n, chunk):
                kept = draw.vertices[:start * 3] + draw.vertices[(start + chunk) * 3:]
                if len(kept) >= 3:
                    yield with_draw(replace(draw, vertices=kept))
    for i, draw in enumerate(case.draws):
        for name, simpler in DRAW_DEFAULTS.items():
            if name not in ("mode", "indices") and getattr(draw, name) != simpler:
                yield replace(case, draws=case.draws[:i] + [replace(draw, **{name: simpler})] + case.draws[i + 1:])
    if case.samples:
        yield replace(case, samples=0)
    if case.depth:
        yield replace(case, depth=False)
    if tuple(case.background) != (0.0, 0.0, 0.0, 0.0, 1.0):
        yield replace(case, background=(0.0, 0.0, 0.0, 0.0, 1.0))
    for k, a in enumerate(case.attachments):
        if a.texture:
            yield replace(case, attachments=case.attachments[:k] + [replace(a, texture=False)] +
                          case.attachments[k + 1:])
    for k in range(len(case.attachments)):
        if len(case.attachments) > 1:
            yield _without_attachment(case, k)
    for k, a in enumerate(case.attachments):
        if a.output != a.components:
            yield replace(case, attachments=case.attachments[:k] + [replace(a, output=a.components)] +
                          case.attachments[k + 1:])
    yield from _simpler_values(case)


PLAIN = (0.0, 0.5, 1.0)      # values the shrinker leaves as they are


def _plain(value):
    return any(value == plain and np.signbit(value) == np.signbit(plain) for plain in PLAIN)


def _simpler(values, plain):
    """`values` with one of them made `plain`, each in turn (those not plain already)."""
    for k, value in enumerate(values):
        if not _plain(value):
            yield tuple(values[:k]) + (plain,) + tuple(values[k + 1:])


def _simpler_values(case):
    """The case with one number made plain: a channel of the background or of a clear, a scale, a column of a
    draw's colours or integers (what is left says which values a difference needs)."""
    for background in _simpler(tuple(case.background[:4]), 0.5):
        yield replace(case, background=background + tuple(case.background[4:]))
    for i, draw in enumerate(case.draws):
        def with_draw(**changes):
            return replace(case, draws=case.draws[:i] + [replace(draw, **changes)] + case.draws[i + 1:])
        if draw.clear is not None:
            for clear in _simpler(tuple(draw.clear[:4]), 0.5):
                yield with_draw(clear=clear + tuple(draw.clear[4:]))
        for scale in _simpler(tuple(draw.scale), 1.0):
            yield with_draw(scale=scale)
        rows = np.asarray(draw.vertices, np.float64)
        for column in range(4, COLUMNS):
            plain = 0.5 if column < 8 else 0.0
            if not all(_plain(value) for value in rows[:, column]):
                simpler = rows.copy()
                simpler[:, column] = plain
                yield with_draw(vertices=simpler.tolist())


def shrink(case, renderers, kind, budget=400):
    """Greedily simplify the case while it keeps differing (or failing) the same way."""
    tries, progress, seen = 0, True, {case.to_json()}
    while progress and tries < budget:
        progress = False
        for candidate in candidates(case):
            text = candidate.to_json()
            if text in seen:
                continue
            seen.add(text)
            tries += 1
            if renderers.check(candidate).matches(kind):
                case, progress = candidate, True
                break
            if tries >= budget:
                break
    return case


# ---------------------------------------------------------------- scene files

SCENE_TEMPLATE = '''"""Minimal case found by `python -m pipeline fuzz-states` (case {index} of seed {seed}): {kind}.
{description}
{where}
The image `python -m pipeline compare` shows is the {shown} buffer's bytes as fbo.read gives them (NaNs made
one NaN), each pixel's bytes padded with 255 to whole RGBA pixels side by side."""
import sys

from pipeline.tools.state_fuzz import Case, render_scene

{shaders}

SIZE = {size}
CASE = Case.from_json({text!r})
SHOW = {show}   # the buffer the image shows: a colour attachment's index, or -1 for the depth


def render(ctx):
    return render_scene(ctx, CASE, sys.modules[__name__], SHOW)
'''


def buffer_image(array):
    """A buffer (H, W, C) of any dtype as an RGBA8 image of its bytes (NaNs made one NaN)."""
    array = np.array(array)
    if array.dtype.kind == "f":
        array[np.isnan(array)] = np.nan
    height, width = array.shape[:2]
    data = array.view(np.uint8).reshape(height, width, -1)
    padding = -data.shape[2] % 4
    if padding:
        data = np.concatenate([data, np.full((height, width, padding), 255, np.uint8)], axis=2)
    return np.ascontiguousarray(data.reshape(height, -1, 4))


def render_scene(ctx, case, shaders, show):
    from .scene import program_pair
    fbo = render_case(ctx, case, program_pair(ctx, python=(shaders.vertex, shaders.fragment)))
    return buffer_image(read_buffers(fbo, case)[show])


def write_scene(case, outcome, seed, index, path):
    labels = buffer_labels(case)
    show = labels.index(outcome.labels[0]) if outcome.status == "differ" else 0
    shown = "depth" if labels[show] == "depth" else f"attachment {show} ({labels[show][7:]})"
    shaders = shader_source(case.signature).split('"""', 2)[2].replace("from pipeline.glsl import *\n", "").strip()
    path.write_text(SCENE_TEMPLATE.format(
        index=index, seed=seed, kind=outcome.kind, description=case.describe() + "; " + (
            ", ".join(features(case)) or "default state") + ".",
        where=outcome.where or outcome.message, shown=shown, size=tuple(case.size), text=case.to_json(),
        show=show if labels[show] != "depth" else -1,
        shaders="from pipeline.glsl import *\n\n\n" + shaders))


# ---------------------------------------------------------------- campaigns

@dataclass
class Found:
    index: int
    outcome: Outcome           # of the minimal case
    case: Case                 # the minimal case
    path: Path | None


@dataclass
class Campaign:
    cases: int = 0
    outcomes: Counter = field(default_factory=Counter)   # status -> cases
    refusals: Counter = field(default_factory=Counter)   # message -> cases
    found: list = field(default_factory=list)            # [Found] of the differing and failing cases
    leaks: list = field(default_factory=list)            # [(index, Outcome)] differing from this process only
    denormals_kept_from: int | None = None               # the case after which the probe first kept denormals


def fuzz(indices, seed, out_dir=None, layouts=48, progress=True, shrink_budget=400, renderers=None):
    """Draws and compares the cases `indices` of `seed`; shrinks each that differs or fails and writes it into
    out_dir. Returns the Campaign."""
    from tqdm import tqdm
    out_dir = Path(out_dir) if out_dir is not None else Path("fuzz_states_output")
    renderers = renderers or Renderers(out_dir)
    result = Campaign()
    bar = tqdm(list(indices), desc="fuzz-states", unit="case", disable=not progress)
    for index in bar:
        case = random_case(seed, index, layouts)
        outcome = renderers.check(case, fresh=True)
        result.cases += 1
        result.outcomes[outcome.status] += 1
        if outcome.status == "refused":
            result.refusals[outcome.message] += 1
        elif outcome.status == "llvmpipe leak":
            result.leaks.append((index, outcome))
        elif outcome.status != "identical":
            minimal = shrink(case, renderers, outcome.kind, shrink_budget) if shrink_budget else case
            final = renderers.check(minimal, fresh=True)
            if not final.matches(outcome.kind):      # not reproducible alone: keep the case as drawn
                minimal, final = case, outcome
            out_dir.mkdir(parents=True, exist_ok=True)
            path = out_dir / f"state_{seed}_{index}.py"
            write_scene(minimal, final, seed, index, path)
            result.found.append(Found(index, final, minimal, path))
        if result.denormals_kept_from is None and renderers.denormals_kept():
            result.denormals_kept_from = index
        bar.set_postfix({k: v for k, v in result.outcomes.items()})
    return result


def report(result, seed):
    """Each differing or failing case, then the table of outcomes."""
    lines = []
    for found in result.found:
        lines.append(f"case {found.index}: {found.outcome.kind} [{', '.join(features(found.case)) or 'default state'}]"
                     f"\n    {found.case.describe()}\n    {found.outcome.where or found.outcome.message}"
                     + (f"\n    scene: {found.path}" if found.path else ""))
    for index, outcome in result.leaks:
        lines.append(f"case {index}: differs from this process's llvmpipe only ({outcome.message}): {outcome.where}")
    if result.denormals_kept_from is not None:
        lines.append(f"this process's llvmpipe keeps denormals in the fragment stage from case "
                     f"{result.denormals_kept_from} on (its DAZ/FTZ leaked; see state_fuzz.py)")
    groups = Counter((f.outcome.kind, ", ".join(features(f.case)) or "default state") for f in result.found)
    lines.append(f"\n{'outcome':72}{'cases':>8}")
    lines.append(f"{'identical':72}{result.outcomes['identical']:>8}")
    rows = (("differ", "differing"), ("llvmpipe leak", "differing from this process's llvmpipe only (leaked denormal "
                                                      "state)"),
            ("emulator error", "emulator error"), ("OpenGL error", "OpenGL error"))
    for status, title in rows:
        lines.append(f"{title:72}{result.outcomes[status]:>8}")
        for (kind, state), count in sorted(groups.items()):
            if (status == "differ" and (kind.startswith("colour") or kind == "depth")) or kind.startswith(status):
                lines.append(f"  {kind[:30]:30} {state[:39]:39}{count:>8}")
    lines.append(f"{'refused by the emulator':72}{result.outcomes['refused']:>8}")
    for message, count in result.refusals.most_common():
        lines.append(f"  {message[:110]}" + ("..." if len(message) > 110 else "") + f"  ({count})")
    lines.append(f"{result.cases} cases (seed {seed}): {result.outcomes['identical']} identical, "
                 f"{result.outcomes['differ']} differ ({result.outcomes['llvmpipe leak']} more from this process's "
                 f"llvmpipe only), {result.outcomes['refused']} refused, "
                 f"{result.outcomes['emulator error'] + result.outcomes['OpenGL error']} failed")
    return "\n".join(lines)


def configure_parser(p):
    p.add_argument("--cases", type=int, default=300, help="random cases (default 300)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument("--start", type=int, default=0, help="the first case's index (default 0)")
    p.add_argument("--layouts", type=int, default=48,
                   help="the pool of attachment layouts cases draw from (default 48; 0: a new one per case)")
    p.add_argument("--shrink-budget", type=int, default=400, help="tries to shrink a differing case (default 400)")
    p.add_argument("--out", default="fuzz_states_output", help="where the shaders and minimal scenes go")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args):
    try:
        result = fuzz(range(args.start, args.start + args.cases), args.seed, Path(args.out), args.layouts,
                      not args.no_progress, args.shrink_budget)
    except Exception:
        traceback.print_exc()
        return 2
    print(report(result, args.seed))
    return 1 if result.found else 0


if __name__ == "__main__":
    import sys
    sys.exit(_opengl_main(*sys.argv[1:]))

"""`python -m pipeline fuzz --cases N --seed S`: differential fuzzing against OpenGL.

Each case is a whole random scene: a framebuffer from 1x1 upward, several draws of triangles, strips and
fans given straight in clip space (both signs of w, magnitudes from 1e-6 to 1e6, degenerate triangles,
shared vertices, vertices on pixel centres and on the clip planes), random viewports (partly outside the
framebuffer too), culling and winding, depth functions and mask, clears, and smooth, flat or
noperspective varyings. It is drawn by the emulator and by moderngl, and the colour and depth buffers
compared byte for byte. A case that differs is shrunk to a minimal one and written as a scene file that
`python -m pipeline compare` accepts.

Case i of seed S is made from the generator seeded [S, i] alone, so a campaign can be split any way:
`--jobs N` runs its cases in N local worker processes (each with its own emulator and OpenGL context),
`--scheduler ADDRESS` on a Dask distributed cluster (each worker process likewise); the chunks' results are
put back in case order, so the cases, the verdicts and the shrunk failures are the same however the cases
were split.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from ..api.constants import CULL_FACE, DEPTH_TEST, TRIANGLE_FAN, TRIANGLE_STRIP, TRIANGLES
from ..glsl import flat, noperspective, vec3, vec4
from .scene import program_pair

MODES = {"triangles": TRIANGLES, "strip": TRIANGLE_STRIP, "fan": TRIANGLE_FAN}
DEPTH_FUNCS = ["<", "<=", ">", ">=", "==", "!=", "0", "1"]
INTERPOLATIONS = ["smooth", "flat", "noperspective"]


# ---------------------------------------------------------------- the shader pair every case uses

def fuzz_vertex(in_pos: vec4, in_color: vec3) -> {"v_smooth": vec3, "v_flat": flat(vec3),
                                                 "v_noperspective": noperspective(vec3)}:
    return in_pos, in_color, in_color, in_color


def fuzz_fragment(v_smooth: vec3, v_flat: vec3, v_noperspective: vec3, *, select: int) -> vec4:
    if select == 0:
        return vec4(v_smooth, 1.0)
    if select == 1:
        return vec4(v_flat, 1.0)
    return vec4(v_noperspective, 1.0)


VERTEX_GLSL = """#version 330
in vec4 in_pos;
in vec3 in_color;
smooth out vec3 v_smooth;
flat out vec3 v_flat;
noperspective out vec3 v_noperspective;
void main() {
    gl_Position = in_pos;
    v_smooth = in_color;
    v_flat = in_color;
    v_noperspective = in_color;
}
"""
FRAGMENT_GLSL = """#version 330
uniform int select;
smooth in vec3 v_smooth;
flat in vec3 v_flat;
noperspective in vec3 v_noperspective;
out vec4 f_color;
void main() {
    if (select == 0) f_color = vec4(v_smooth, 1.0);
    else if (select == 1) f_color = vec4(v_flat, 1.0);
    else f_color = vec4(v_noperspective, 1.0);
}
"""


# ---------------------------------------------------------------- cases

@dataclass
class Draw:
    vertices: list                 # rows x y z w r g b (clip space, colour)
    mode: str = "triangles"
    indices: list | None = None
    interpolation: str = "smooth"
    cull_face: str | None = None   # None: culling disabled
    front_face: str = "ccw"
    depth_test: bool = False
    depth_func: str = "<"
    depth_mask: bool = True
    viewport: tuple | None = None  # None: the whole framebuffer
    clear: tuple | None = None     # (r, g, b, depth) before the draw; alpha is always cleared to 0


@dataclass
class Case:
    size: tuple
    draws: list = field(default_factory=list)

    def to_json(self):
        return json.dumps(asdict(self))

    @staticmethod
    def from_json(text):
        data = json.loads(text)
        return Case(tuple(data["size"]), [Draw(**d) for d in data["draws"]])


def _magnitude(rng, shape):
    return rng.choice([-1.0, 1.0], shape) * 10.0 ** rng.uniform(-6, 6, shape)


def random_vertices(rng, count, size):
    """Clip-space positions of one of several kinds, so that hard cases come up often."""
    kind = rng.choice(["ndc", "ndc", "behind", "magnitudes", "pixel_centres", "on_planes"])
    w = rng.uniform(0.2, 3.0, count)
    if kind == "behind":
        w *= rng.choice([-1.0, 1.0], count, p=[0.4, 0.6])
    ndc = rng.uniform(-1.6, 1.6, (count, 3))
    if kind == "pixel_centres":  # x, y on pixel centres of the full-framebuffer viewport, w = 1
        w = np.ones(count)
        for axis, extent in enumerate(size):
            ndc[:, axis] = (rng.integers(0, extent, count) + 0.5) * 2 / extent - 1
    positions = np.concatenate([ndc * w[:, None], w[:, None]], axis=1)
    if kind == "magnitudes":
        positions = _magnitude(rng, (count, 4))
        positions[:, 3] = np.abs(positions[:, 3]) * rng.choice([-1.0, 1.0], count, p=[0.2, 0.8])
    if kind == "on_planes":  # coordinates exactly on x = +-w, y = +-w or z = +-w
        axis = rng.integers(0, 3, count)
        sign = rng.choice([-1.0, 1.0], count)
        positions[np.arange(count), axis] = sign * positions[:, 3]
    if rng.random() < 0.3:  # degenerate: repeat a vertex or make three collinear
        i = rng.integers(0, count)
        j = rng.integers(0, count)
        positions[j] = positions[i] if rng.random() < 0.5 else positions[i] * rng.uniform(0.5, 2.0)
    colours = rng.uniform(-0.2, 1.2, (count, 3)) if rng.random() < 0.2 else rng.random((count, 3))
    return np.concatenate([positions, colours], axis=1).astype(np.float32)


def random_case(rng):
    size = (int(rng.integers(1, 9)), int(rng.integers(1, 9))) if rng.random() < 0.15 else \
        (int(rng.integers(8, 65)), int(rng.integers(8, 65)))
    draws = []
    for _ in range(int(rng.integers(1, 5))):
        mode = str(rng.choice(list(MODES)))
        count = int(rng.integers(3, 31))
        vertices = random_vertices(rng, count, size)
        indices = None
        if rng.random() < 0.4:  # indexed: shared vertices
            indices = rng.integers(0, count, int(rng.integers(3, 40))).tolist()
        viewport = None
        if rng.random() < 0.3:
            w, h = int(rng.integers(1, size[0] * 2 + 1)), int(rng.integers(1, size[1] * 2 + 1))
            viewport = (int(rng.integers(-size[0], size[0])), int(rng.integers(-size[1], size[1])), w, h)
        clear = None
        if rng.random() < 0.2:
            clear = tuple(float(v) for v in rng.random(4))
        draws.append(Draw(
            vertices=vertices.tolist(), mode=mode, indices=indices,
            interpolation=str(rng.choice(INTERPOLATIONS)),
            cull_face=None if rng.random() < 0.5 else str(rng.choice(["back", "front", "front_and_back"])),
            front_face=str(rng.choice(["ccw", "cw"])),
            depth_test=bool(rng.random() < 0.6), depth_func=str(rng.choice(DEPTH_FUNCS)),
            depth_mask=bool(rng.random() < 0.8), viewport=viewport, clear=clear))
    return Case(size, draws)


# ---------------------------------------------------------------- drawing a case

def render_case(ctx, case):
    """Draw the case on either context; returns the framebuffer (colour RGBA8 and DEPTH24)."""
    prog = program_pair(ctx, python=(fuzz_vertex, fuzz_fragment), glsl=(VERTEX_GLSL, FRAGMENT_GLSL))
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(case.size)],
                          depth_attachment=ctx.depth_renderbuffer(case.size))
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
    for draw in case.draws:
        fbo.depth_mask = True
        if draw.clear is not None:
            r, g, b, depth = draw.clear
            fbo.clear(r, g, b, 0.0, depth=depth)
        ctx.viewport = draw.viewport or (0, 0, *case.size)
        flags = (DEPTH_TEST if draw.depth_test else 0) | (CULL_FACE if draw.cull_face else 0)
        ctx.disable(DEPTH_TEST | CULL_FACE)
        ctx.enable(flags)
        if draw.cull_face:
            ctx.cull_face = draw.cull_face
        ctx.front_face = draw.front_face
        ctx.depth_func = draw.depth_func
        fbo.depth_mask = draw.depth_mask
        prog["select"].value = INTERPOLATIONS.index(draw.interpolation)
        vbo = ctx.buffer(np.asarray(draw.vertices, np.float32).tobytes())
        ibo = ctx.buffer(np.asarray(draw.indices, np.int32).tobytes()) if draw.indices else None
        vao = ctx.vertex_array(prog, [(vbo, "4f 3f", "in_pos", "in_color")], index_buffer=ibo)
        vao.render(MODES[draw.mode])
    fbo.depth_mask = True
    return fbo


def read_buffers(fbo, size):
    colour = np.frombuffer(fbo.read(components=4), np.uint8).reshape(size[1], size[0], 4)
    depth = np.frombuffer(fbo.read(attachment=-1, components=1, dtype="f4"), np.float32).reshape(size[1], size[0])
    return colour, depth


class Renderers:
    """The emulator and the reference, drawing cases side by side."""

    def __init__(self):
        import pipeline
        from . import reference
        self.emulator = pipeline.create_context()
        self.reference = reference.create_context()
        reference.reset_state(self.reference)

    def draw(self, case):
        emulated = read_buffers(render_case(self.emulator, case), case.size)
        with self.reference:
            expected = read_buffers(render_case(self.reference, case), case.size)
        return emulated, expected


def classify(emulated, expected):
    """None when identical, else the kind of difference: coverage, depth, 1-LSB or colour."""
    (colour_e, depth_e), (colour_r, depth_r) = emulated, expected
    if (colour_e[..., 3] != colour_r[..., 3]).any():
        return "coverage"
    if not np.array_equal(depth_e.view(np.uint32), depth_r.view(np.uint32)):
        return "depth"
    difference = np.abs(colour_e.astype(int) - colour_r.astype(int)).max() if colour_e.size else 0
    if difference == 0:
        return None
    return "1-LSB" if difference == 1 else "colour"


# ---------------------------------------------------------------- shrinking

def as_triangle_list(draw, first_provoking=False):
    """The draw rewritten as a non-indexed TRIANGLES list of the same triangles in the order setup gets them
    (under the first-vertex convention with first_provoking). `draw` has vertices, mode and indices."""
    from ..geometry.primitive_assembly import triangle_order
    sequence = np.asarray(draw.indices if draw.indices else range(len(draw.vertices)), np.int64)
    order = sequence[triangle_order(MODES[draw.mode], len(sequence), first_provoking=first_provoking)]
    vertices = np.asarray(draw.vertices)[order.reshape(-1)]
    return replace(draw, vertices=vertices.tolist(), mode="triangles", indices=None)


def _candidates(case):
    """Smaller or simpler variants of the case, most promising first."""
    for i in range(len(case.draws)):
        if len(case.draws) > 1:
            yield replace(case, draws=case.draws[:i] + case.draws[i + 1:])
    for i, draw in enumerate(case.draws):
        def with_draw(new, i=i):
            return replace(case, draws=case.draws[:i] + [new] + case.draws[i + 1:])
        if draw.mode != "triangles" or draw.indices:
            yield with_draw(as_triangle_list(draw))
            continue
        n = len(draw.vertices) // 3
        for chunk in (n // 2, n // 4, 1):
            if chunk < 1:
                continue
            for start in range(0, n, chunk):
                kept = draw.vertices[:start * 3] + draw.vertices[(start + chunk) * 3:]
                if len(kept) >= 3:
                    yield with_draw(replace(draw, vertices=kept))
        for name, simpler in (("cull_face", None), ("depth_test", False), ("viewport", None), ("clear", None),
                              ("depth_mask", True), ("depth_func", "<"), ("interpolation", "smooth")):
            if getattr(draw, name) != simpler:
                yield with_draw(replace(draw, **{name: simpler}))


def shrink(case, renderers, kind, budget=400):
    """Greedily simplify the case while it keeps differing in the same way."""
    tries = 0
    progress = True
    while progress and tries < budget:
        progress = False
        for candidate in _candidates(case):
            tries += 1
            if classify(*renderers.draw(candidate)) == kind:
                case, progress = candidate, True
                break
            if tries >= budget:
                break
    return case


SCENE_TEMPLATE = '''"""Minimal case found by `python -m pipeline fuzz` ({kind}): {where}."""
from pipeline.tools.fuzz import Case, render_case

SIZE = {size}
BACKGROUND = (0, 0, 0, 0)
CASE = Case.from_json({text!r})


def render(ctx):
    return render_case(ctx, CASE)
'''


def describe_difference(emulated, expected):
    (colour_e, depth_e), (colour_r, depth_r) = emulated, expected
    colour = np.abs(colour_e.astype(int) - colour_r.astype(int)).max(axis=2)
    depth = depth_e.view(np.uint32) != depth_r.view(np.uint32)
    y, x = np.unravel_index(np.argmax(colour + depth * 256), colour.shape)
    return (f"pixel ({x}, {y}): emulator {tuple(colour_e[y, x].tolist())} depth {float(depth_e[y, x])}, "
            f"OpenGL {tuple(colour_r[y, x].tolist())} depth {float(depth_r[y, x])}; {int((colour > 0).sum())} "
            f"colour and {int(depth.sum())} depth values differ")


def write_scene(case, kind, where, path):
    path.write_text(SCENE_TEMPLATE.format(kind=kind, where=where, size=tuple(case.size), text=case.to_json()))


# ---------------------------------------------------------------- command line

CHUNK = 20   # cases per task handed to a worker


@dataclass
class Outcome:
    """One case's result: its verdict (classify's kind, or None), a digest of the emulator's colour and depth
    bytes (the same whoever drew it), and for a differing case the shrunk case and where it differs."""
    index: int
    kind: str | None
    digest: str
    minimal: str | None = None     # Case.to_json()
    where: str | None = None


_worker_renderers = None   # each worker process's own Renderers, made by its first chunk


def run_chunk(seed, indices, shrink_budget=400):
    """Draw (and shrink) the cases `indices` of `seed` in this process: a list of Outcome."""
    global _worker_renderers
    if _worker_renderers is None:
        _worker_renderers = Renderers()
    renderers, outcomes = _worker_renderers, []
    for index in indices:
        case = random_case(np.random.default_rng([seed, index]))
        emulated, expected = renderers.draw(case)
        kind = classify(emulated, expected)
        digest = hashlib.sha1(emulated[0].tobytes() + emulated[1].tobytes()).hexdigest()
        outcome = Outcome(index, kind, digest)
        if kind is not None:
            minimal = shrink(case, renderers, kind, shrink_budget)
            outcome.minimal, outcome.where = minimal.to_json(), describe_difference(*renderers.draw(minimal))
        outcomes.append(outcome)
    return outcomes


def _chunks(cases):
    return [list(range(start, min(start + CHUNK, cases))) for start in range(0, cases, CHUNK)]


def _in_this_process(seed, chunks, shrink_budget, advance):
    for chunk in chunks:
        yield run_chunk(seed, chunk, shrink_budget)
        advance(len(chunk))


def _in_processes(seed, chunks, shrink_budget, advance, jobs):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    # spawned, not forked: a fork would copy this process's OpenGL context and Numba's thread pools; the
    # emulator's threads shared among the workers, so that together they use the cores once
    threads = max(1, (os.cpu_count() or 1) // jobs)
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn"), initializer=_use_threads,
                             initargs=(threads,)) as pool:
        futures = {pool.submit(run_chunk, seed, chunk, shrink_budget): len(chunk) for chunk in chunks}
        for future in as_completed(futures):
            yield future.result()
            advance(futures[future])


def _use_threads(count):
    import numba
    numba.set_num_threads(min(count, numba.config.NUMBA_NUM_THREADS))


def _on_cluster(seed, chunks, shrink_budget, advance, scheduler):
    from distributed import Client, as_completed
    with Client(scheduler) as client:
        futures = client.map(run_chunk, [seed] * len(chunks), chunks, [shrink_budget] * len(chunks), pure=False)
        sizes = {future.key: len(chunk) for future, chunk in zip(futures, chunks)}
        for future in as_completed(futures):
            yield future.result()
            advance(sizes[future.key])


def fuzz(cases, seed, out_dir=None, progress=True, shrink_budget=400, jobs=1, scheduler=None):
    """Run `cases` cases from `seed` here, in `jobs` local processes, or on the Dask cluster at `scheduler`;
    returns (found: {kind: [(case index, minimal case, description)]}, the Outcome of every case in order)."""
    from tqdm import tqdm
    chunks = _chunks(cases)
    with tqdm(total=cases, desc="fuzz", unit="case", disable=not progress) as bar:
        if scheduler is not None:
            results = _on_cluster(seed, chunks, shrink_budget, bar.update, scheduler)
        elif jobs > 1:
            results = _in_processes(seed, chunks, shrink_budget, bar.update, jobs)
        else:
            results = _in_this_process(seed, chunks, shrink_budget, bar.update)
        outcomes = sorted((o for chunk in results for o in chunk), key=lambda o: o.index)
    found = {}
    for outcome in outcomes:
        if outcome.kind is None:
            continue
        minimal = Case.from_json(outcome.minimal)
        found.setdefault(outcome.kind, []).append((outcome.index, minimal, outcome.where))
        if out_dir is not None:
            out_dir.mkdir(parents=True, exist_ok=True)
            write_scene(minimal, outcome.kind, outcome.where, out_dir / f"fuzz_{seed}_{outcome.index}.py")
    return found, outcomes


def configure_parser(p):
    p.add_argument("--cases", type=int, default=1000, help="number of random scenes (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first case (default 0)")
    p.add_argument("--out", default="fuzz_output", help="where minimal failing scenes go (default fuzz_output/)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="local worker processes, each with its own OpenGL context (default 1: this process)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask distributed scheduler (tcp://host:8786): its workers draw the cases")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args):
    if args.jobs < 1:
        print("pipeline fuzz: error: --jobs must be at least 1", file=sys.stderr)
        return 2
    found, _ = fuzz(args.cases, args.seed, Path(args.out), progress=not args.no_progress, jobs=args.jobs,
                    scheduler=args.scheduler)
    differing = sum(len(v) for v in found.values())
    print(f"{args.cases} cases from seed {args.seed}: {args.cases - differing} identical, {differing} differ")
    for kind, items in sorted(found.items()):
        print(f"  {kind}: {len(items)} ({100 * len(items) / args.cases:.2f}%)")
        for index, _, where in items[:5]:
            print(f"    case {index} -> {args.out}/fuzz_{args.seed}_{index}.py: {where}")
    return 1 if differing else 0

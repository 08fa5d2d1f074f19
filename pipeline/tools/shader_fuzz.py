"""`python -m pipeline fuzz-shaders --programs N --seed S`: random shader programs, many in one process.

The scene fuzzer (`fuzz`) varies geometry under one pair of shaders; this one varies the shaders. Each case
is a random fragment shader, written as a Python file with its GLSL twin from the same expression tree:
float and vec3 arithmetic over varyings, uniforms and temporaries, the built-ins the emulator ports from
llvmpipe, branches, helper functions and discard. A valid program is compiled and drawn by both
pipelines and compared byte for byte; about a third of the cases are broken on purpose (a type error, an
unknown swizzle, an undefined name, recursion, an import) and must be refused with a ShaderCompileError
naming the file. Programs are compiled, refused and loaded from the kernel cache one after another in one
process, which is how issue 13's crash came about: the campaign runs in a child process (so that a crash
is reported, not fatal), then again in a fresh one over the same programs, which then load every kernel
from the on-disk cache.

Expressions avoid what NIR rewrites with a different rounding (a constant next to a constant of the same
operation, which NIR reassociates) and what the emulator is known to do otherwise (README, Agreement).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CONSTANTS = (0.5, 0.25, 0.75, 1.5, 2.0, 0.125, 3.0)
FLOAT_LEAVES = ("v_b", "u_s", "v_a.x", "v_a.y", "v_a.z", "u_v.y")
VEC3_LEAVES = ("v_a", "u_v", "v_a.zyx", "u_v.yzx")
UNARY = ("abs", "floor", "fract", "sin", "cos", "exp2")
BROKEN = ("type error", "unknown swizzle", "undefined name", "recursion", "import")

VERTEX_PYTHON = '''from pipeline.glsl import *


def vertex(in_pos: vec2, in_a: vec3, in_b: float) -> {"v_a": vec3, "v_b": float}:
    return vec4(in_pos, 0.0, 1.0), in_a, in_b
'''
VERTEX_GLSL = """#version 330
in vec2 in_pos;
in vec3 in_a;
in float in_b;
out vec3 v_a;
out float v_b;
void main() {
    gl_Position = vec4(in_pos, 0.0, 1.0);
    v_a = in_a;
    v_b = in_b;
}
"""


class _Expressions:
    """Random typed expressions, spelled the same in Python and GLSL."""

    def __init__(self, rng, temporaries, leaves=(FLOAT_LEAVES, VEC3_LEAVES)):
        self.rng, self.temporaries, self.leaves = rng, temporaries, dict(zip(("float", "vec3"), leaves))

    def leaf(self, kind):
        names = [n for n, k in self.temporaries.items() if k == kind] + list(self.leaves[kind])
        return str(self.rng.choice(names))

    def constant(self):
        return repr(float(self.rng.choice(CONSTANTS)))

    def make(self, kind, depth):
        rng = self.rng
        if depth == 0 or rng.random() < 0.25:
            return self.leaf(kind)
        choice = rng.integers(8)
        if choice == 0:   # a leaf with a constant: the only place constants go (no reassociation)
            op = str(rng.choice(["+", "-", "*"]))
            return f"({self.leaf(kind)} {op} {self.constant()})"
        if choice in (1, 2):
            op = str(rng.choice(["+", "-", "*"]))
            return f"({self.make(kind, depth - 1)} {op} {self.make(kind, depth - 1)})"
        if choice == 3:
            return f"{rng.choice(UNARY)}({self.make(kind, depth - 1)})"
        if choice == 4:
            return f"mix({self.make(kind, depth - 1)}, {self.make(kind, depth - 1)}, {self.make('float', depth - 1)})"
        if choice == 5:
            return f"clamp({self.make(kind, depth - 1)}, 0.0, 1.0)"
        if choice == 6:
            op = str(rng.choice(["min", "max"]))
            return f"{op}({self.make(kind, depth - 1)}, {self.make(kind, depth - 1)})"
        if kind == "float":
            return f"dot({self.make('vec3', depth - 1)}, {self.make('vec3', depth - 1)})"
        return f"({self.make('vec3', depth - 1)} * {self.make('float', depth - 1)})"


@dataclass
class ShaderCase:
    name: str
    python: str           # the fragment shader module (the vertex shader is VERTEX_PYTHON)
    glsl: str             # its GLSL twin
    broken: str | None    # what is wrong with it (BROKEN), or None
    line: int | None      # the broken line


def random_case(rng, name):
    """A random fragment shader, valid or broken on purpose."""
    broken = str(rng.choice(BROKEN)) if rng.random() < 1 / 3 else None
    temporaries = {}
    expressions = _Expressions(rng, temporaries)
    helper = rng.random() < 0.5
    python = ["from pipeline.glsl import *", "", ""]
    glsl_helpers, body, glsl_body = [], [], []
    if helper or broken == "recursion":
        inner = _Expressions(rng, {}, (("y", "x.x", "x.z"), ("x", "x.zyx")))
        value = inner.make("vec3", 2)
        if broken == "recursion":
            value = "shade(x * 0.5, y)"
        python += ["def shade(x: vec3, y: float) -> vec3:", f"    return {value}", "", ""]
        glsl_helpers.append(f"vec3 shade(vec3 x, float y) {{ return {value}; }}")
    python.append("def fragment(v_a: vec3, v_b: float, *, u_s: float, u_v: vec3) -> vec4:")
    for i in range(int(rng.integers(1, 4))):
        kind = str(rng.choice(["float", "vec3"]))
        value = expressions.make(kind, 3)
        body.append(f"    t{i} = {value}")
        glsl_body.append(f"    {kind} t{i} = {value};")
        temporaries[f"t{i}"] = kind
    if rng.random() < 0.4:   # a branch over a temporary
        name_, kind = next(iter(temporaries.items()))
        condition, value = expressions.make("float", 2), expressions.make(kind, 2)
        body.append(f"    if {condition} > 0.5:\n        {name_} = {value}")   # one statement
        glsl_body.append(f"    if ({condition} > 0.5) {name_} = {value};")
    if rng.random() < 0.2:
        condition = expressions.make("float", 1)
        body.append(f"    if {condition} > 0.75:\n        discard()")
        glsl_body.append(f"    if ({condition} > 0.75) discard;")
    colour = expressions.make("vec3", 2)
    if helper or broken == "recursion":
        colour = f"shade({colour}, {expressions.make('float', 1)})"
    broken_line = None
    if broken in ("type error", "unknown swizzle", "undefined name", "import"):
        statement = {"type error": "    t_bad = v_a + vec4(1.0)", "unknown swizzle": "    t_bad = v_a.xyq",
                     "undefined name": "    t_bad = v_a * undefined_value", "import": "    import math"}[broken]
        body.insert(int(rng.integers(len(body) + 1)), statement)
    body.append(f"    return vec4(clamp({colour}, 0.0, 1.0), 1.0)")
    python = "\n".join(python + body + [""]).split("\n")
    if broken is not None:
        marker = {"recursion": "shade(x * 0.5, y)"}.get(broken, "t_bad" if broken != "import" else "import math")
        broken_line = next(i + 1 for i, line in enumerate(python) if marker in line)
    glsl = "\n".join(["#version 330", "uniform float u_s;", "uniform vec3 u_v;", "in vec3 v_a;", "in float v_b;",
                      "out vec4 f_color;", *glsl_helpers, "void main() {", *glsl_body,
                      f"    f_color = vec4(clamp({colour}, 0.0, 1.0), 1.0);", "}", ""])
    return ShaderCase(name, "\n".join(python), glsl, broken, broken_line)


def _draw(ctx, program, vertices):
    """The case's triangle; OpenGL drops the uniforms and attributes a shader does not use, so only those
    it has are set (the others are padding in the buffer's format)."""
    for name, value in (("u_s", 0.375), ("u_v", (0.25, 0.625, 0.875))):
        if name in program:
            program[name].value = value
    fields = [(name, fmt) if name in program else (None, pad)
              for name, fmt, pad in (("in_pos", "2f", "8x"), ("in_a", "3f", "12x"), ("in_b", "f", "4x"))]
    content = (ctx.buffer(vertices.tobytes()), " ".join(f for _, f in fields), *[n for n, _ in fields if n])
    vao = ctx.vertex_array(program, [content])
    fbo = ctx.simple_framebuffer((24, 16))
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao.render()
    return np.frombuffer(fbo.read(components=4), np.uint8)


def run_cases(programs, seed, folder, progress=True):
    """Draw or refuse each case in this process; returns the counts and the differing or mis-handled cases."""
    from tqdm import tqdm

    import pipeline

    from . import reference
    emulator, opengl = pipeline.create_context(), reference.create_context()
    reference.reset_state(opengl)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "fuzz_vertex.py").write_text(VERTEX_PYTHON)
    vertex = _load(folder / "fuzz_vertex.py", "fuzz_vertex").vertex
    vertices = np.array([[-0.95, -0.9, 0.1, 0.8, 0.3, 0.2], [0.9, -0.8, 0.9, 0.2, 0.6, 0.9],
                         [0.0, 0.95, 0.4, 0.5, 1.0, 0.6]], "f4")
    counts = {"identical": 0, "different": 0, "refused": 0, "wrongly handled": 0}
    problems = []
    for index in tqdm(range(programs), desc="fuzz-shaders", unit="program", disable=not progress):
        case = random_case(np.random.default_rng([seed, index]), f"shader_{seed}_{index}")
        path = folder / f"{case.name}.py"
        if not path.exists() or path.read_text() != case.python:
            path.write_text(case.python)
        (folder / f"{case.name}.frag").write_text(case.glsl)
        try:
            fragment = _load(path, case.name).fragment
            program = emulator.program(vertex_shader=vertex, fragment_shader=fragment)
        except pipeline.ShaderCompileError as error:
            if case.broken is not None and f"{path}:{case.line}:" in str(error):
                counts["refused"] += 1
            else:
                counts["wrongly handled"] += 1
                problems.append((case.name, case.broken, f"refused: {error}"))
            continue
        except Exception as error:  # anything but a ShaderCompileError is a bug of ours
            counts["wrongly handled"] += 1
            problems.append((case.name, case.broken, f"{type(error).__name__}: {error}"))
            continue
        if case.broken is not None:
            counts["wrongly handled"] += 1
            problems.append((case.name, case.broken, "accepted"))
            continue
        emulated = _draw(emulator, program, vertices)
        with opengl:
            expected = _draw(opengl, opengl.program(vertex_shader=VERTEX_GLSL, fragment_shader=case.glsl), vertices)
        same = np.array_equal(emulated, expected)
        counts["identical" if same else "different"] += 1
        if not same:
            problems.append((case.name, None, f"{np.mean(emulated == expected):.1%} of bytes equal"))
    return counts, problems


def _load(path, name):
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def configure_parser(p):
    p.add_argument("--programs", type=int, default=200, help="random programs per pass (default 200)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument("--out", default="fuzz_shaders_output", help="where the programs are written")
    p.add_argument("--passes", type=int, default=2,
                   help="processes run over the same programs, one after another (default 2: cold, then warm)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)


def run(args):
    folder = Path(args.out)
    if args.child:
        counts, problems = run_cases(args.programs, args.seed, folder, progress=not args.no_progress)
        print(json.dumps({"counts": counts, "problems": problems}))
        return 0
    status = 0
    for number in range(1, args.passes + 1):
        command = [sys.executable, "-m", "pipeline", "fuzz-shaders", "--child", "--programs", str(args.programs),
                   "--seed", str(args.seed), "--out", str(folder)] + (["--no-progress"] if args.no_progress else [])
        child = subprocess.run(command, stdout=subprocess.PIPE, text=True, env=dict(os.environ))
        if child.returncode != 0:
            print(f"pass {number}: the process died with status {child.returncode} (a crash is a bug)")
            return 1
        result = json.loads(child.stdout.strip().splitlines()[-1])
        counts, problems = result["counts"], result["problems"]
        print(f"pass {number}: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
        for name, broken, what in problems[:10]:
            print(f"    {folder / name}.py ({broken or 'valid'}): {what.splitlines()[0]}")
        status |= 1 if problems else 0
    return status

"""`python -m pipeline fuzz-expressions --expressions N --seed S`: random expressions, bit for bit.

Each expression is a random tree over the dialect's float, vec3, int, bvec3, ivec3 and uvec3 values
(varyings, uniforms, gl_FragCoord), operators (integer ones included: // % & | ^ << >>), conversions, built-ins
(the integer, relational and matrix ones too), selects and local arrays. A program
evaluates up to --per-program of them, one per block of 8x8 pixels, and writes the 32 bits of each value
as the four bytes of its pixel (floatBitsToInt; every NaN as one pattern), so a difference in the last bit
shows. The program is drawn by the emulator, by the emulator in debug mode, and by llvmpipe through its
translation (pipeline.glsl_source); any expression whose bits differ is shrunk: its subtrees are replaced
by their operands or by leaves as long as the difference stays (in the same pixels, so on the same
inputs), down to a minimal expression.

Constants go only next to a leaf (`v_b * 0.75`): NIR folds and reassociates constants in more ways than
compiler/algebraic.py mirrors (README, Agreement). Exit codes: 0 no difference, 1 differences, 2 error.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

BLOCK = 8                     # pixels per side of an expression's block
FLOAT_LEAVES = ("v_a.x", "v_a.y", "v_a.z", "v_b", "u_s", "gl_FragCoord.x")
VEC3_LEAVES = ("v_a", "u_v", "v_a.zxy")
INT_LEAVES = ("column", "row", "u_i")
BVEC3_LEAVES = ("lessThan(v_a, u_v)", "greaterThanEqual(v_a.zxy, v_a)")
IVEC3_LEAVES = ("ivec3(column, row, u_i)", "ivec3(v_a * 1000.0)")
UVEC3_LEAVES = ("(uvec3(column, row, u_i) * 2654435761)", "floatBitsToUint(v_a)")
LEAVES = {"float": FLOAT_LEAVES, "vec3": VEC3_LEAVES, "int": INT_LEAVES, "bvec3": BVEC3_LEAVES,
          "ivec3": IVEC3_LEAVES, "uvec3": UVEC3_LEAVES}
INTEGER_VECTORS = ("ivec3", "uvec3")
# the dialect's other values, each spelled with a {k} per operand: (type, template, operand types)
TEMPLATES = (
    ("float", "atan({0}, {1})", ("float", "float")),
    ("vec3", "atan({0}, {1})", ("vec3", "vec3")),
    ("float", "determinant(mat3({0}, {1}, {2}))", ("vec3", "vec3", "vec3")),
    ("vec3", "(inverse(mat3({0}, {1}, {2})) * {3})", ("vec3", "vec3", "vec3", "vec3")),
    ("vec3", "mix({0}, {1}, {2})", ("vec3", "vec3", "bvec3")),
    ("float", "({1} if any({0}) else {2})", ("bvec3", "float", "float")),
    ("vec3", "({1} if all({0}) else {2})", ("bvec3", "vec3", "vec3")),
    ("float", "array(float, 2)({0}, {1})[{2} & 1]", ("float", "float", "int")),
    ("vec3", "array(vec3, 3)({0}, {1}, {2})[abs({3} % 3)]", ("vec3", "vec3", "vec3", "int")),
    ("int", "abs({0})", ("int",)), ("int", "sign({0})", ("int",)), ("int", "min({0}, {1})", ("int", "int")),
    ("int", "max({0}, {1})", ("int", "int")), ("int", "clamp({0}, {1}, {2})", ("int", "int", "int")),
    ("int", "(1 if isnan({0}) else 0)", ("float",)),
    ("bvec3", "lessThan({0}, {1})", ("vec3", "vec3")), ("bvec3", "notEqual({0}, {1})", ("vec3", "vec3")),
    ("bvec3", "not_({0})", ("bvec3",)), ("bvec3", "equal(floor({0}), floor({1}))", ("vec3", "vec3")),
    ("bvec3", "isnan({0})", ("vec3",)),
    # integer vectors: conversions (out-of-range ones too), operators, built-ins, their bits
    ("ivec3", "ivec3({0})", ("vec3",)), ("uvec3", "uvec3({0} * 1e9)", ("vec3",)), ("uvec3", "uvec3({0})", ("ivec3",)),
    ("ivec3", "ivec3({0})", ("uvec3",)), ("vec3", "vec3({0})", ("ivec3",)), ("vec3", "vec3({0})", ("uvec3",)),
    ("ivec3", "({0} * {1})", ("ivec3", "ivec3")), ("uvec3", "({0} * {1})", ("uvec3", "uvec3")),
    ("ivec3", "({0} // {1})", ("ivec3", "ivec3")), ("uvec3", "({0} // {1})", ("uvec3", "uvec3")),
    ("ivec3", "({0} % {1})", ("ivec3", "ivec3")), ("uvec3", "({0} % {1})", ("uvec3", "uvec3")),
    ("ivec3", "({0} + {1} * 7)", ("ivec3", "ivec3")), ("uvec3", "({0} - {1})", ("uvec3", "uvec3")),
    ("ivec3", "({0} >> {1})", ("ivec3", "uvec3")), ("uvec3", "({0} >> {1})", ("uvec3", "ivec3")),
    ("uvec3", "({0} ^ ({1} << 5))", ("uvec3", "uvec3")), ("ivec3", "(~{0} & {1})", ("ivec3", "ivec3")),
    ("ivec3", "abs({0})", ("ivec3",)), ("ivec3", "sign({0})", ("ivec3",)),
    ("ivec3", "clamp({0}, -9, {1})", ("ivec3", "int")), ("uvec3", "min({0}, {1})", ("uvec3", "uvec3")),
    ("uvec3", "max({0}, uint(7))", ("uvec3",)), ("ivec3", "floatBitsToInt({0})", ("vec3",)),
    ("uvec3", "floatBitsToUint({0})", ("vec3",)), ("vec3", "intBitsToFloat({0} & ivec3(0x3FFFFFFF))", ("ivec3",)),
    ("vec3", "uintBitsToFloat({0} >> 2)", ("uvec3",)),
    ("bvec3", "lessThan({0}, {1})", ("ivec3", "ivec3")), ("bvec3", "greaterThanEqual({0}, {1})", ("uvec3", "uvec3")),
    ("bvec3", "equal({0}, {1})", ("ivec3", "ivec3")),
    ("int", "{0}.y", ("ivec3",)), ("int", "int({0}.z)", ("uvec3",)), ("float", "float({0}.x)", ("uvec3",)),
    ("float", "float({0}[1] >> 3)", ("ivec3",)),
)
FLOAT_CONSTANTS = (0.5, 0.25, 0.75, 1.5, 3.0, 0.125, 7.0)
INT_CONSTANTS = (3, 7, 255, 1000003, -5, 31, 33)
UNARY = ("abs", "floor", "ceil", "fract", "trunc", "sign", "sin", "cos", "exp2", "sqrt", "inversesqrt", "log2",
         "exp", "log", "round", "roundEven", "radians", "tan", "asin", "acos", "atan", "normalize")
BINARY_CALLS = ("min", "max", "mod", "step", "pow", "reflect")
TERNARY_CALLS = ("mix", "clamp", "smoothstep", "fma", "faceforward")
FLOAT_OPERATORS = ("+", "-", "*", "/")
INT_OPERATORS = ("+", "-", "*", "//", "%", "&", "|", "^", "<<", ">>")


@dataclass(frozen=True)
class Node:
    """An expression tree: `kind` is leaf, constant, operator, call, select, component or template (`text`
    with a {k} for each child)."""
    kind: str
    type: str
    text: str
    children: tuple = ()

    def source(self):
        """The expression in the dialect (also what the translator reads)."""
        c = [child.source() for child in self.children]
        if self.kind in ("leaf", "constant"):
            return self.text
        if self.kind == "operator":
            return f"({c[0]} {self.text} {c[1]})" if len(c) == 2 else f"({self.text}{c[0]})"
        if self.kind == "select":
            return f"({c[2]} if {c[0]} < {c[1]} else {c[3]})"
        if self.kind == "component":
            return f"{c[0]}.{self.text}"
        if self.kind == "template":                 # text with a {k} for each child
            return self.text.format(*c)
        return f"{self.text}({', '.join(c)})"

    def nodes(self):
        yield self
        for child in self.children:
            yield from child.nodes()

    def size(self):
        return sum(1 for _ in self.nodes())


def _leaf(rng, type_):
    return Node("leaf", type_, str(rng.choice(LEAVES[type_])))


def _template(rng, type_, depth):
    choices = [t for t in TEMPLATES if t[0] == type_]
    _, text, operands = choices[int(rng.integers(len(choices)))]
    return Node("template", type_, text, tuple(random_expression(rng, t, depth - 1) for t in operands))


def random_expression(rng, type_, depth):
    """A random expression of `type_` (float, vec3 or int), at most `depth` operations deep."""
    if depth == 0 or rng.random() < 0.2:
        return _leaf(rng, type_)
    sub = lambda t=type_: random_expression(rng, t, depth - 1)
    if type_ in ("bvec3", *INTEGER_VECTORS) or rng.random() < 0.15:
        return _template(rng, type_, depth)
    if type_ == "int":
        choice = rng.integers(6)
        if choice == 0:
            constant = Node("constant", "int", str(int(rng.choice(INT_CONSTANTS))))
            return Node("operator", "int", str(rng.choice(INT_OPERATORS)), (_leaf(rng, "int"), constant))
        if choice in (1, 2):
            return Node("operator", "int", str(rng.choice(INT_OPERATORS)), (sub(), sub()))
        if choice == 3:
            return Node("operator", "int", str(rng.choice(["-", "~"])), (sub(),))
        if choice == 4:
            return Node("call", "int", "floatBitsToInt", (sub("float"),))
        return Node("select", "int", "", (sub("float"), sub("float"), sub(), sub()))
    choice = rng.integers(10)
    if choice == 0:           # a constant next to a leaf: the only place constants go
        constant = Node("constant", "float", repr(float(rng.choice(FLOAT_CONSTANTS))))
        return Node("operator", type_, str(rng.choice(["+", "-", "*"])), (_leaf(rng, type_), constant))
    if choice in (1, 2):
        other = type_ if type_ == "float" or rng.random() < 0.7 else "float"
        pair = (sub(), sub(other)) if rng.random() < 0.5 else (sub(other), sub())
        return Node("operator", type_, str(rng.choice(FLOAT_OPERATORS)), pair)
    if choice == 3:
        name = str(rng.choice(UNARY[:-1] if type_ == "float" else UNARY))
        return Node("call", type_, name, (sub(),))
    if choice == 4:
        name = str(rng.choice(BINARY_CALLS if type_ == "vec3" else BINARY_CALLS[:-1]))
        return Node("call", type_, name, (sub(), sub()))
    if choice == 5:
        name = str(rng.choice(TERNARY_CALLS if type_ == "vec3" else TERNARY_CALLS[:-1]))
        return Node("call", type_, name, (sub(), sub(), sub()))
    if choice == 6:
        return Node("select", type_, "", (sub("float"), sub("float"), sub(), sub()))
    if type_ == "float":
        if choice == 7:
            return Node("call", "float", str(rng.choice(["dot", "distance"])), (sub("vec3"), sub("vec3")))
        if choice == 8:
            return Node("call", "float", "length", (sub("vec3"),))
        return Node("call", "float", "float", (sub("int"),)) if rng.random() < 0.5 else \
            Node("component", "float", str(rng.choice(list("xyz"))), (sub("vec3"),))
    if choice == 7:
        return Node("call", "vec3", "cross", (sub(), sub()))
    if choice == 8:
        return Node("call", "vec3", "vec3", (sub("float"), sub("float"), sub("float")))
    return Node("component", "vec3", str(rng.choice(["zxy", "yzx", "xxz"])), (sub(),))


def shrink(expression, still_differs):
    """The smallest expression found by replacing one subtree at a time (by one of its operands of the same
    type, or by a leaf of its type) while `still_differs` holds; greedy, smallest replacement first."""
    improved = True
    while improved:
        improved = False
        for path, node in sorted(_subtrees(expression), key=lambda item: -item[1].size()):
            candidates = [c for c in node.children if c.type == node.type]
            candidates += [Node("leaf", node.type, leaf) for leaf in LEAVES[node.type]]
            for candidate in sorted(candidates, key=Node.size):
                if candidate.size() >= node.size():
                    continue
                smaller = _replaced(expression, path, candidate)
                if still_differs(smaller):
                    expression, improved = smaller, True
                    break
            if improved:
                break
    return expression


def _subtrees(node, path=()):
    yield path, node
    for index, child in enumerate(node.children):
        yield from _subtrees(child, path + (index,))


def _replaced(node, path, new):
    if not path:
        return new
    children = list(node.children)
    children[path[0]] = _replaced(children[path[0]], path[1:], new)
    return replace(node, children=tuple(children))


# --- the programs ---

VERTEX = '''
def vertex(in_pos: vec2, in_a: vec3, in_b: float) -> {"v_a": vec3, "v_b": float}:
    return vec4(in_pos, 0.0, 1.0), in_a, in_b
'''

PACK = '''
def pack(bits: int) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def bits_of(x: float) -> int:
    return 2143289344 if isnan(x) else floatBitsToInt(x)
'''


def program_source(expressions):
    """A shader module whose fragment shader evaluates expression k in the k-th block of pixels."""
    lines = ["from pipeline.glsl import *", VERTEX, PACK, "",
             "def fragment(v_a: vec3, v_b: float, gl_FragCoord: vec4, *, u_s: float, u_v: vec3, u_i: int) -> vec4:",
             "    column, row = int(gl_FragCoord.x), int(gl_FragCoord.y)",
             f"    which = column // {BLOCK}"]
    for index, expression in enumerate(expressions):
        keyword = "if" if index == 0 else "elif"
        lines.append(f"    {keyword} which == {index}:")
        if expression.type == "vec3":
            lines += [f"        value = {expression.source()}",
                      "        part = value.x if row % 3 == 0 else (value.y if row % 3 == 1 else value.z)",
                      "        return pack(bits_of(part))"]
        elif expression.type == "float":
            lines.append(f"        return pack(bits_of({expression.source()}))")
        else:
            lines.append(f"        return pack({expression.source()})")
    lines += ["    return vec4(0.0)", ""]
    return "\n".join(lines)


def _draw(ctx, program, count):
    size = (BLOCK * count, BLOCK)
    quad = np.array([(-1, -1, -2.0, 0.5, 3.0, 0.1), (1, -1, 3.0, -1.5, 0.25, 4.0), (1, 1, 0.5, 2.5, -2.0, 1.7),
                     (-1, -1, -2.0, 0.5, 3.0, 0.1), (1, 1, 0.5, 2.5, -2.0, 1.7), (-1, 1, 1.25, -0.75, 1.5, 0.6)],
                    "f4")
    for name, value in (("u_s", 0.375), ("u_v", (0.25, -0.625, 1.875)), ("u_i", -12345)):
        if name in program:
            program[name].value = value
    fields = [(name, fmt) if name in program else (None, pad)
              for name, fmt, pad in (("in_pos", "2f", "8x"), ("in_a", "3f", "12x"), ("in_b", "f", "4x"))]
    vao = ctx.vertex_array(program, [(ctx.buffer(quad.tobytes()), " ".join(f for _, f in fields),
                                      *[n for n, _ in fields if n])])
    fbo = ctx.simple_framebuffer(size)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao.render()
    pixels = np.frombuffer(fbo.read(components=4), np.uint8).reshape(BLOCK, size[0], 4)
    return [pixels[:, k * BLOCK:(k + 1) * BLOCK] for k in range(count)]


class Evaluator:
    """Draws programs of expressions on the emulator (compiled and debug) and on llvmpipe; one module file
    per program, in `folder`."""

    def __init__(self, folder):
        import pipeline

        from . import reference
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.compiled, self.debug = pipeline.create_context(), pipeline.create_context(debug=True)
        self.opengl = reference.create_context()
        reference.reset_state(self.opengl)
        self.count = 0

    def differences(self, expressions):
        """For each expression: None if the three pipelines give the same bits, else what differs."""
        from pipeline import glsl_source

        from .scene import load_module
        self.count += 1
        path = self.folder / f"expressions_{self.count}.py"
        path.write_text(program_source(expressions))
        module = load_module(path)
        compiled = _draw(self.compiled, self.compiled.program(vertex_shader=module.vertex,
                                                              fragment_shader=module.fragment), len(expressions))
        debug = _draw(self.debug, self.debug.program(vertex_shader=module.vertex, fragment_shader=module.fragment),
                      len(expressions))
        vertex_glsl, fragment_glsl = glsl_source(module.vertex, module.fragment)
        with self.opengl:
            program = self.opengl.program(vertex_shader=vertex_glsl, fragment_shader=fragment_glsl)
            opengl = _draw(self.opengl, program, len(expressions))
        found = []
        for emulated, debugged, expected in zip(compiled, debug, opengl):
            what = []
            if not np.array_equal(emulated, expected):
                what.append(f"llvmpipe differs in {np.count_nonzero((emulated != expected).any(axis=2))} of 64 values")
            if not np.array_equal(emulated, debugged):
                what.append(f"debug mode differs in {np.count_nonzero((emulated != debugged).any(axis=2))} of 64")
            found.append("; ".join(what) or None)
        return found

    def differs_at(self, index, expression):
        """Whether the expression differs in the block `index` (its pixels, so its inputs, are those of the
        block where it was found: a difference can depend on the inputs)."""
        return self.differences([_PADDING] * index + [expression])[index] is not None


_PADDING = Node("leaf", "float", "v_b")


def run_campaign(expressions, seed, per_program, folder, progress=True, shrink_found=True):
    """Evaluate `expressions` random expressions; returns [(expression source, what differs, shrunk source)]."""
    from tqdm import tqdm
    evaluator = Evaluator(folder)
    rng = np.random.default_rng(seed)
    found = []
    with tqdm(total=expressions, desc="fuzz-expressions", unit="expr", disable=not progress) as bar:
        done = 0
        while done < expressions:
            batch = [random_expression(rng, str(rng.choice(["float", "vec3", "int"])), int(rng.integers(2, 6)))
                     for _ in range(min(per_program, expressions - done))]
            for index, (expression, what) in enumerate(zip(batch, evaluator.differences(batch))):
                if what is not None:
                    small = shrink(expression, lambda e: evaluator.differs_at(index, e)) if shrink_found else expression
                    found.append((expression.source(), what, small.source()))
            done += len(batch)
            bar.update(len(batch))
    return found


def configure_parser(p):
    p.add_argument("--expressions", type=int, default=500, help="random expressions (default 500)")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    p.add_argument("--per-program", type=int, default=24, help="expressions compiled together (default 24)")
    p.add_argument("--out", default="fuzz_expressions_output", help="where the programs are written")
    p.add_argument("--no-shrink", action="store_true", help="report differences without shrinking them")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args):
    found = run_campaign(args.expressions, args.seed, args.per_program, args.out, not args.no_progress,
                         not args.no_shrink)
    print(f"{args.expressions} expressions (seed {args.seed}): {len(found)} differ")
    if found:
        print(f"{'shrunk to':60} what differs")
        for source, what, small in found:
            print(f"{small:60} {what}")
    return 1 if found else 0

"""Mesa's algebraic rewrites of float arithmetic, mirrored: before llvmpipe compiles a shader, Mesa rewrites
expressions in ways that change their value (src/compiler/nir/nir_opt_algebraic.py, run on every GLSL shader; its
`~` rules are "inexact", allowed because GLSL arithmetic is not `precise`), so the emulator evaluates the
rewritten expression too.

Each rule is declared once, below, as a pair of dialect expressions. `a`, `b`, `c` match any expression of the
rewritten expression's float type (scalar or vector), `p`, `q` a product and `r` anything else (NIR's is_fmul
and is_not_fmul), `K`, `C` any constant (folded in float32 where the replacement combines them); a number
matches that constant (a literal, or a vector constructor of equal literals: NIR sees a splat); `+` and `*`
match either way round, and one variable matches one value (x*y is y*x), as in NIR. NIR sees dot, length,
distance and cross as scalar arithmetic (nir_lower_alu_to_scalar runs first), so these are written out
component by component where their operands allow it without repeating a call, and the rules apply inside;
reflect, normalize and faceforward are written as their dot products, which are then written out.
Every rule is checked against llvmpipe (tests/conformance/test_algebraic.py).

mix(x, y, t) is lowered as nir_lower_flrp lowers it (per component; sharing is modelled between two vector mixes
or two scalar ones, not a vector's component and a scalar mix, where llvmpipe's choice was not found).

A constant may come from the module (`GAMMA = 2.0`) or from a local assigned once with a literal: Mesa propagates
both before it rewrites (tests/scenes/constant_folds.py: 15.7% of pixels equal without this, 100% with). Below
the rewritten expression, a rule sees through a local assigned once from names that do not change, as NIR's
SSA values let it (`y = sqrt(x); y * y` is `fsqrt(x) * fsqrt(x)` to NIR; tests/scenes/through_locals.py: 15.0%
of pixels equal without this, 100% with); #1227's inner sum only through a local read once (is_used_once).

Not mirrored: locals written more than once (NIR's SSA form splits them), the built-ins
it expands otherwise (smoothstep, refract...), and the rest of its ~580 rules; Mesa 22.3's
passes and rules are summarised in notes/mesa-float-rewrites.md. The translator keeps the tree as written:
Mesa rewrites the translation itself."""
import ast
from copy import deepcopy
from dataclasses import dataclass

import numpy as np

from ..shading.types import _Vec, _swizzle, vector_size
from .typecheck import position

RULES = (
    # nir_opt_algebraic.py: pow by constants
    ("pow(a, 1.0)", "a"),
    ("pow(a, 2.0)", "a * a"),
    ("pow(a, 4.0)", "(a * a) * (a * a)"),
    ("exp2(log2(a) * b)", "pow(a, b)"),            # 2^(lg2(a)*b) = a^b; then the rules above
    # inexact identities (`~`)
    ("log2(sqrt(a))", "0.5 * log2(a)"),
    ("sqrt(a) * sqrt(a)", "abs(a)"),
    ("a * 1.0", "a"),
    ("a + 0.0", "a"),
    ("a * 0.0", "0.0"),
    ("a * -1.0", "-a"),
    ("-a * b", "-(a * b)"),                           # nir_opt_algebraic.py: negation up multiplication chains
    ("0.0 - a", "-a"),                                # GLSL IR first: so cross(vec3(0.0), v) is -0.0
    ("a - 0.0", "a"),
    ("a - a", "0.0"),
    ("(a + b) - a", "b"),
    ("a + (b - a)", "b"),
    # exponentials and logarithms of each other (nir_opt_algebraic.py; GLSL IR's exp(log(a)) and log(exp(a)) come
    # out the same through exp and log written out, as 1 / log2(e) * log2(e) is 1.0 in float32)
    ("exp2(log2(a))", "a"),
    ("log2(exp2(a))", "a"),
    ("log2(1.0 / a)", "-log2(a)"),
    ("log2(inversesqrt(a))", "-0.5 * log2(a)"),
    ("log2(pow(a, b))", "b * log2(a)"),
    ("sqrt(exp2(a))", "exp2(0.5 * a)"),
    ("1.0 / exp2(a)", "exp2(-a)"),
    ("inversesqrt(exp2(a))", "exp2(-0.5 * a)"),
    ("exp2(a) * exp2(b)", "exp2(a + b)"),
    ("1.0 / (1.0 / a)", "a"),
    ("1.0 / inversesqrt(a)", "sqrt(a)"),
    # float(int(x)) truncates (#619)
    ("float(int(a))", "trunc(a)"),
    # a common factor taken out (`~fadd` #45)
    ("a * b + a * c", "a * (b + c)"),
    # constants gathered (K, C: constants, folded in float32 as nir_opt_constant_folding does; #1210, #1217, #1218)
    ("K + (a + C)", "a + (K + C)"),
    ("(a + C) - K", "a + (C - K)"),
    ("(a - C) + K", "a + (K - C)"),
    ("(a - C) - K", "a - (C + K)"),
    ("K - (a + C)", "(K - C) - a"),
    ("K - (a - C)", "(K + C) - a"),
    ("K * (a * C)", "a * (K * C)"),
    # a sum of two products and a third term: the term added to the first product (#1227)
    ("(p + q) + r", "(p + r) + q"),
    ("(p + q) - r", "(p - r) + q"),                   # a - b is a + -b to NIR
    ("(p - q) - r", "(p - r) - q"),
)
_VARIABLES = ("a", "b", "c", "p", "q", "r")
_CONSTANTS = ("K", "C")
_PRODUCTS, _NOT_PRODUCTS = ("p", "q"), ("r",)      # NIR's is_fmul and is_not_fmul (through a negation)
_INNER_USED_ONCE = {f"{search} -> {replace}" for search, replace in RULES if search.startswith("(p ")}  # #1227
_COMMUTATIVE = (ast.Add, ast.Mult)


@dataclass(frozen=True)
class Rule:
    search: ast.expr
    replace: ast.expr
    text: str
    commutative: dict       # id of each commutative operation of `search` -> its index (nir_algebraic.py)
    flips: int              # how many: the matcher tries 2**flips orders of their operands


def _parse(text):
    return ast.parse(text, mode="eval").body


def _commutative_operations(pattern):
    """nir_algebraic.py's __index_comm_exprs: the pattern's commutative operations whose two operands differ,
    numbered depth first from the root; nir_search.c then tries the orders of their operands as the bits of
    0, 1, 2, ...: bit i swaps operation i's operands."""
    found = {}

    def number(node, base):
        count = 0
        if isinstance(node, ast.BinOp) and isinstance(node.op, _COMMUTATIVE) and \
                ast.dump(node.left) != ast.dump(node.right):
            found[id(node)] = base
            count = 1
        children = [node.left, node.right] if isinstance(node, ast.BinOp) else [node.operand] if isinstance(
            node, ast.UnaryOp) else list(node.args) if isinstance(node, ast.Call) else []
        for child in children:
            count += number(child, base + count)
        return count

    return found, number(pattern, 0)


def _rule(search, replace):
    pattern = _parse(search)
    return Rule(pattern, _parse(replace), f"{search} -> {replace}", *_commutative_operations(pattern))


COMPILED_RULES = tuple(_rule(search, replace) for search, replace in RULES)
# the built-ins the replacements call, which the rewritten code must reach under names of the pipeline's own
CALLED = sorted({node.func.id for rule in COMPILED_RULES for node in ast.walk(rule.replace)
                 if isinstance(node, ast.Call)} | {"sqrt", "mix", "dot", "inversesqrt", "exp", "exp2", "log", "log2", "min",
                                                   "max", "sign", "abs"})   # for built-ins written out
_FLOAT_TYPES = ("float", "vec2", "vec3", "vec4")
_TYPE, _BLOCK = "pipeline_type", "pipeline_block"     # attributes of the nodes: their types, a mix call's block
# GLSL IR runs before NIR: its `0 - a -> -a` sees the zeros of the source and of its own rules (x - x of one
# expression written twice; cross(vec3(0.0), v) is -0.0), not those only NIR finds (x*y - y*x, equal only to its
# commutative value numbering: cross(v, v)); NIR folds those as constants (0.0 - 0.0 is +0.0). Measured.
_NIR = "pipeline_nir_constant"
_HYPERBOLIC = ("sinh", "cosh", "tanh", "asinh", "acosh", "atanh")
_LOG2E = np.float32(1.4426950408889634)          # glsl_to_nir's nir_fmul_imm(M_LOG2E), and 1 / M_LOG2E
_LN2 = np.float32(1.0 / 1.4426950408889634)
_GLSL_IR_ONLY = {"0.0 - a -> -a"}



class Algebraic(ast.NodeTransformer):
    """Writes out the built-ins NIR scalarizes and applies RULES to a function's float expressions, innermost
    first, until none applies.
    `types` maps an expression's position to its type in every typing of the function (None where they differ);
    `builtin_name(call)` is the dialect built-in or vector constructor a call names (or None); `names` the
    pipeline's names for CALLED and the vector constructors."""

    def __init__(self, types, builtin_name, names, module_values):
        self.types, self.names, self.module_values = types, names, module_values
        self.rule_needs_once = False
        self.commutative, self.flips = {}, 0      # the rule being matched: its operations' operand orders
        own = {names[stem]: stem for stem in (*CALLED, "vec2", "vec3", "vec4")}       # the replacements' calls
        self.builtin_name = lambda call: own.get(getattr(call.func, "id", None)) or builtin_name(call)

    def type_of(self, node):
        if hasattr(node, _TYPE):                      # a node this pass made
            return getattr(node, _TYPE)
        return self.types.get(position(node)) if hasattr(node, "end_col_offset") else None

    @staticmethod
    def new(node, type_, where):
        """A node this pass makes: of `type_` (kept on the node, and on its copies), at `where`'s place in the
        file (for errors and debuggers)."""
        setattr(node, _TYPE, type_)
        return ast.copy_location(node, where)

    @staticmethod
    def copy(node):
        return deepcopy(node)

    def call(self, stem, arguments, type_, where):
        function = self.new(ast.Name(self.names[stem], ast.Load()), None, where)
        return self.new(ast.Call(function, arguments, []), type_, where)

    def float_typed(self, node):
        return self.type_of(node) in _FLOAT_TYPES

    def visit(self, node):
        if isinstance(node, ast.FunctionDef):
            self.constants = self.known_constants(node)
            self.mix_pairs = self.mixes_sharing(node)
        return self.simplified(super().visit(node), 0)

    def simplified(self, node, depth):
        """The expression with a built-in written out or a rule applied, and the new parts simplified in turn
        (exp2(log2(a) * 2.0) -> pow(a, 2.0) -> a * a), at most 8 rewrites deep."""
        if isinstance(node, ast.expr) and hasattr(node, "end_col_offset") and depth < 8:
            rewritten = self.expand(node) or self.rewrite(node)
            if rewritten is not None:
                return self.children_first(rewritten, depth + 1)
        return node

    def children_first(self, node, depth):
        for field, value in ast.iter_fields(node):
            if isinstance(value, list):
                setattr(node, field, [self.children_first(v, depth) if isinstance(v, ast.expr) else v for v in value])
            elif isinstance(value, ast.expr):
                setattr(node, field, self.children_first(value, depth))
        return self.simplified(node, depth)

    def expand(self, node):
        """dot, length, distance and cross of vectors whose components can be written out, scalarized as NIR has
        them before its rewrites (dot3 is (a.z*b.z + a.y*b.y) + a.x*b.x, as shading/geometric.py sums it), else
        None."""
        name = self.builtin_name(node) if isinstance(node, ast.Call) else None
        if isinstance(node, (ast.BinOp, ast.UnaryOp)) and self.type_of(node) == "vec3" and any(
                isinstance(n, ast.Call) and self.builtin_name(n) == "cross" for n in ast.walk(node)):
            components = [self.component(node, k, node) for k in range(3)]      # arithmetic on a cross product:
            if None not in components:                                         # per component, as NIR has it
                return self.call("vec3", components, "vec3", node)
        if name == "mix" and self.type_of(node.args[2]) in _FLOAT_TYPES:
            return self.mix(node, *node.args)
        if name in _HYPERBOLIC and self.float_typed(node):
            return self.hyperbolic(name, node, node.args[0])
        if name in ("exp", "log") and self.float_typed(node) and self.rewrite(self.copy(node)) is None:
            return self.natural(name, node, node.args[0])
        if name in ("reflect", "normalize", "faceforward") and self.type_of(node) in _FLOAT_TYPES[1:] and all(
                self.writable(argument, node) for argument in node.args):
            return self.geometric(name, node, *node.args)
        if name not in ("dot", "length", "distance", "cross"):
            return None
        n = vector_size(self.type_of(node.args[0]) or "float")
        if n == 1 or self.type_of(node) is None:
            return None
        components = [[self.component(argument, k, node) for k in range(n)] for argument in node.args]
        if any(c is None for column in components for c in column):
            return None
        if name == "cross":
            return self.call("vec3", [self.cross(*components, k, node) for k in range(3)], "vec3", node)
        if name == "distance":                          # length(a - b)
            components = [[self.new(ast.BinOp(a, ast.Sub(), b), "float", node) for a, b in zip(*components)]]
        left, right = (components[0], components[1]) if name == "dot" else \
            (components[0], [self.copy(c) for c in components[0]])
        total = None
        for k in reversed(range(n)):
            product = self.new(ast.BinOp(left[k], ast.Mult(), right[k]), "float", node)
            total = product if total is None else self.new(ast.BinOp(total, ast.Add(), product), "float", node)
        return total if name == "dot" else self.call("sqrt", [total], "float", node)

    def natural(self, name, node, a):
        """glsl_to_nir's exp and log (after GLSL IR's rules, which see them first): exp2(a * log2(e)) and
        log2(a) * (1 / log2(e)), the constants rounded to float32, so that NIR's rules see the products."""
        type_ = self.type_of(node)
        if name == "exp":
            return self.call("exp2", [self.new(ast.BinOp(a, ast.Mult(), self.number(_LOG2E, node)), type_, node)],
                             type_, node)
        return self.new(ast.BinOp(self.call("log2", [a], type_, node), ast.Mult(), self.number(_LN2, node)), type_,
                        node)

    def hyperbolic(self, name, node, x):
        """sinh ... atanh as Mesa's GLSL compiler writes them (builtin_functions.cpp _sinh ... _atanh)."""
        type_ = self.type_of(node)
        operation = lambda left, op, right: self.new(ast.BinOp(left, op, right), type_, node)
        call = lambda stem, *arguments: self.call(stem, list(arguments), type_, node)
        copy = self.copy
        if name in ("sinh", "cosh", "tanh"):
            t = call("min", call("max", x, self.number(-10.0, node)), self.number(10.0, node)) if name == "tanh" else x
            rising = lambda: call("exp", copy(t))
            falling = lambda: call("exp", self.new(ast.UnaryOp(ast.USub(), copy(t)), type_, node))
            if name == "tanh":
                return operation(operation(rising(), ast.Sub(), falling()), ast.Div(),
                                 operation(rising(), ast.Add(), falling()))
            return operation(self.number(0.5, node), ast.Mult(),
                             operation(rising(), ast.Sub() if name == "sinh" else ast.Add(), falling()))
        if name in ("asinh", "acosh"):
            root = call("sqrt", operation(operation(copy(x), ast.Mult(), copy(x)),
                                          ast.Add() if name == "asinh" else ast.Sub(), self.number(1.0, node)))
            if name == "acosh":
                return call("log", operation(copy(x), ast.Add(), root))
            return operation(call("sign", copy(x)), ast.Mult(), call("log", operation(call("abs", copy(x)), ast.Add(),
                                                                                      root)))
        return operation(self.number(0.5, node), ast.Mult(), call("log", operation(
            operation(self.number(1.0, node), ast.Add(), copy(x)), ast.Div(),
            operation(self.number(1.0, node), ast.Sub(), copy(x)))))

    def number(self, value, where):
        return self.new(ast.Constant(float(np.float32(value))), "float", where)

    def known_constants(self, function):
        """Names whose value is a known number, as Mesa propagates constants (do_constant_propagation,
        do_constant_variable): the module's numbers (and vectors of one number repeated) the function reads, and
        locals assigned once, with a literal, and never written otherwise. Also the locals whose value a rule may
        look through, as NIR's SSA values let it (self.definitions: assigned once, from names that do not change),
        and how often each name is read (self.uses)."""
        writes, values = {}, {}
        for node in ast.walk(function):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target] if isinstance(
                node, (ast.AnnAssign, ast.AugAssign, ast.For)) else []
            for target in targets:
                for name in (n.id for n in ast.walk(target) if isinstance(n, ast.Name)):
                    writes[name] = writes.get(name, 0) + 1
                    if isinstance(node, (ast.Assign, ast.AnnAssign)) and isinstance(target, ast.Name) and \
                            target.id == name and node.value is not None:
                        values[name] = _constant_value(node.value, self.builtin_name, {})
        arguments = function.args
        local = set(writes) | {a.arg for a in arguments.args + arguments.kwonlyargs + arguments.posonlyargs}
        constants = {name: value for name, value in values.items() if writes[name] == 1 and value is not None}
        self.definitions, self.uses = {}, {}
        for node in ast.walk(function):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
                self.uses[node.id] = self.uses.get(node.id, 0) + 1
            if isinstance(node, (ast.Assign, ast.AnnAssign)) and node.value is not None:
                target = node.targets[0] if isinstance(node, ast.Assign) else node.target
                if isinstance(target, ast.Name) and writes.get(target.id) == 1:
                    self.definitions[target.id] = node.value
        stable = lambda name: writes.get(name, 0) <= 1          # a parameter never written, a local written once
        self.definitions = {name: value for name, value in self.definitions.items()
                            if all(stable(n.id) and n.id != name for n in ast.walk(value) if isinstance(n, ast.Name))}
        for node in ast.walk(function):
            if isinstance(node, ast.Name) and node.id not in local and node.id in self.module_values:
                value = _number(self.module_values[node.id])
                if value is not None:
                    constants[node.id] = value
        return constants

    def mixes_sharing(self, function):
        """The (block, role, value, t) keys, per component, that two or more of the function's scalarized
        mix(x, y, t) calls share: the same x and t, or the same y and t, in one block of statements (nir_lower_flrp
        then keeps both exact; in different branches NIR loads the same input as different values)."""
        counts = {}
        for block, expression in _expressions_by_block(function.body):
            for node in ast.walk(expression):
                if isinstance(node, ast.Call) and self.builtin_name(node) == "mix" and len(node.args) == 3 and \
                        self.type_of(node.args[2]) in _FLOAT_TYPES:
                    setattr(node, _BLOCK, block)
                    for k in range(vector_size(self.type_of(node) or "float")):
                        for key in self.mix_keys(node, node.args, k):
                            counts[key] = counts.get(key, 0) + 1
        return {key for key, count in counts.items() if count > 1}

    def mix_keys(self, call, arguments, k):
        block = (getattr(call, _BLOCK, None), self.type_of(call))
        x, y, t = (self.component_text(a, k, call) for a in arguments)
        return (block, "x", x, t), (block, "y", y, t)

    def component_text(self, node, k, where):
        if self.type_of(node) == "float":
            return self.canonical(node)
        component = self.component(node, k, where)
        return self.canonical(component) if component is not None else f"{self.canonical(node)}[{k}]"

    def mix(self, node, x, y, t):
        """mix(x, y, t) with a float t as Mesa computes it: GLSL IR's lrp simplifications (opt_algebraic.cpp), then
        nir_lower_flrp's choice, per component, between `x + t*(y - x)` (shading/scalar.py's mix) and the exact
        `x*(1 - t) + y*t` (notes/mesa-float-rewrites.md, 1.5)."""
        type_, constant = self.type_of(node), lambda e: _constant_value(e, self.builtin_name, self.constants)
        xv, yv, tv = constant(x), constant(y), constant(t)
        if tv == 0.0 or self.canonical(x) == self.canonical(y):
            return self.copy(x)
        if tv == 1.0:
            return self.copy(y)
        if xv == 0.0:
            return self.new(ast.BinOp(self.copy(y), ast.Mult(), self.copy(t)), type_, node)
        if yv == 0.0:
            return self.new(ast.BinOp(self.copy(x), ast.Mult(), self.one_minus(t, tv, node)), type_, node)
        near = xv is not None and yv is not None and xv != 0.0 and yv != 0.0 and \
            abs(np.frexp(np.float32(xv))[1] - np.frexp(np.float32(yv))[1]) <= 11
        if near:
            return None                               # the fast form: the dialect's mix
        if xv in (1.0, -1.0):                         # (1 - t) + y*t, (-1 + t) + y*t
            start = self.new(ast.BinOp(self.copy(x), ast.Sub() if xv == 1.0 else ast.Add(), self.copy(t)), type_, node)
            return self.new(ast.BinOp(start, ast.Add(), self.new(ast.BinOp(self.copy(y), ast.Mult(), self.copy(t)),
                                                                  type_, node)), type_, node)
        n = vector_size(type_)
        exact = [yv in (1.0, -1.0) or tv is not None or bool(set(self.mix_keys(node, (x, y, t), k)) & self.mix_pairs)
                 for k in range(n)]
        if all(exact):
            return self.exact_mix(x, y, t, tv, type_, node)
        if not any(exact):
            return None
        components = [[self.component(a, k, node) if self.type_of(a) != "float" else self.copy(a) for a in (x, y, t)]
                      for k in range(n)]
        if any(c is None for column in components for c in column):
            return None
        parts = [self.exact_mix(*column, tv, "float", node) if exact_k else
                 self.call("mix", column, "float", node) for column, exact_k in zip(components, exact)]
        return self.call(type_, parts, type_, node)

    def one_minus(self, t, tv, where):
        if tv is not None:
            return self.new(ast.Constant(float(np.float32(1.0) - np.float32(tv))), "float", where)
        return self.new(ast.BinOp(self.new(ast.Constant(1.0), "float", where), ast.Sub(), self.copy(t)),
                        self.type_of(t), where)

    def exact_mix(self, x, y, t, tv, type_, where):
        """x*(1 - t) + y*t."""
        x_part = self.new(ast.BinOp(self.copy(x), ast.Mult(), self.one_minus(t, tv, where)), type_, where)
        y_part = self.new(ast.BinOp(self.copy(y), ast.Mult(), self.copy(t)), type_, where)
        return self.new(ast.BinOp(x_part, ast.Add(), y_part), type_, where)

    def is_product(self, node):
        """NIR's is_fmul: a product, through a negation and through a local holding one."""
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            node = node.operand
        if isinstance(node, ast.Name) and node.id in self.definitions:
            return self.is_product(self.definitions[node.id])
        return isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mult)

    def canonical(self, node, depth=0):
        """A text two expressions of one value share: + and * operands sorted, locals by their values."""
        if isinstance(node, ast.Name) and node.id in self.definitions and depth < 8:
            return self.canonical(self.definitions[node.id], depth + 1)
        if isinstance(node, ast.BinOp):
            parts = [self.canonical(node.left, depth), self.canonical(node.right, depth)]
            return f"({type(node.op).__name__} {' '.join(sorted(parts) if isinstance(node.op, _COMMUTATIVE) else parts)})"
        if isinstance(node, ast.UnaryOp):
            return f"({type(node.op).__name__} {self.canonical(node.operand, depth)})"
        if isinstance(node, ast.Call):
            return f"({ast.dump(node.func)} {' '.join(self.canonical(a, depth) for a in node.args)})"
        if isinstance(node, ast.Attribute):
            return f"({self.canonical(node.value, depth)}.{node.attr})"
        return ast.dump(node)

    def writable(self, node, where):
        """Whether every component of a vector can be written out (so repeating it repeats no call)."""
        return all(self.component(node, k, where) is not None for k in range(vector_size(self.type_of(node) or "")))

    def geometric(self, name, node, *arguments):
        """reflect, normalize and faceforward as shading/geometric.py computes them, with their dot products
        in the open (to be written out in turn, and rewritten)."""
        type_, copy = self.type_of(node), self.copy
        if name == "normalize":
            v, = arguments
            scale = self.call("inversesqrt", [self.call("dot", [copy(v), copy(v)], "float", node)], "float", node)
            return self.new(ast.BinOp(copy(v), ast.Mult(), scale), type_, node)
        if name == "reflect":                                # i - (2.0 * dot(n, i)) * n
            i, n = arguments
            twice = self.new(ast.BinOp(self.new(ast.Constant(2.0), "float", node), ast.Mult(),
                                       self.call("dot", [copy(n), copy(i)], "float", node)), "float", node)
            return self.new(ast.BinOp(copy(i), ast.Sub(), self.new(ast.BinOp(twice, ast.Mult(), copy(n)), type_, node)),
                            type_, node)
        n, i, reference = arguments                          # n if dot(nref, i) < 0.0 else -n
        test = self.new(ast.Compare(self.call("dot", [copy(reference), copy(i)], "float", node), [ast.Lt()],
                                    [self.new(ast.Constant(0.0), "float", node)]), "bool", node)
        return self.new(ast.IfExp(test, copy(n), self.new(ast.UnaryOp(ast.USub(), copy(n)), type_, node)), type_, node)

    def cross(self, a, b, k, where):
        """Component k of cross(a, b) from the components of a and b: a.y*b.z - b.y*a.z, ... (shading/geometric.py)."""
        i, j = (k + 1) % 3, (k + 2) % 3
        first = self.new(ast.BinOp(self.copy(a[i]), ast.Mult(), self.copy(b[j])), "float", where)
        second = self.new(ast.BinOp(self.copy(b[i]), ast.Mult(), self.copy(a[j])), "float", where)
        return self.new(ast.BinOp(first, ast.Sub(), second), "float", where)

    def component(self, node, k, where):
        """Component k of a vector expression, written out without repeating a call: a variable's or member's
        component, a swizzle's, a constructor's argument, a cross product's, componentwise arithmetic of such
        (a scalar operand without calls is repeated); else None."""
        type_ = self.type_of(node)
        if type_ == "float":
            return self.copy(node) if not any(isinstance(n, ast.Call) for n in ast.walk(node)) else None
        if type_ not in _FLOAT_TYPES:
            return None
        swizzle = isinstance(node, ast.Attribute) and _swizzle(node.attr, 4) is not None
        if isinstance(node, (ast.Name, ast.Subscript)) or (isinstance(node, ast.Attribute) and not swizzle):
            return self.new(ast.Attribute(self.copy(node), "xyzw"[k], ast.Load()), "float", where)
        if swizzle:
            return self.component(node.value, _swizzle(node.attr, 4)[k], where)
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div)):
            left, right = self.component(node.left, k, where), self.component(node.right, k, where)
            return None if left is None or right is None else self.new(ast.BinOp(left, node.op, right), "float", where)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            operand = self.component(node.operand, k, where)
            return None if operand is None else self.new(ast.UnaryOp(ast.USub(), operand), "float", where)
        name = self.builtin_name(node) if isinstance(node, ast.Call) else None
        if name in ("vec2", "vec3", "vec4"):
            parts = [(argument, c) for argument in node.args for c in range(vector_size(self.type_of(argument) or ""))]
            parts = parts * 4 if len(parts) == 1 else parts              # a splat
            if len(parts) <= k or any(self.type_of(a) not in _FLOAT_TYPES for a, _ in parts):
                return None
            return self.component(*parts[k], where)
        if name == "cross":
            columns = [[self.component(argument, c, where) for c in range(3)] for argument in node.args]
            return None if any(c is None for column in columns for c in column) else self.cross(*columns, k, where)
        return None

    def rewrite(self, node):
        if not self.float_typed(node) or isinstance(node, ast.Name):     # a local is rewritten where it is assigned
            return None
        self.matched_type = self.type_of(node)
        from_nir = any(getattr(n, _NIR, False) for n in ast.walk(node))
        folded = self.folded_nir_constants(node) if from_nir else None
        if folded is not None:
            return folded
        for rule in COMPILED_RULES:
            if rule.text in _GLSL_IR_ONLY and from_nir:
                continue
            self.rule_needs_once = rule.text in _INNER_USED_ONCE
            bound = None
            self.commutative = rule.commutative
            for self.flips in range(1 << rule.flips):          # nir_search.c: the first order that matches
                bound = self.match(rule.search, node, {})
                if bound is not None:
                    break
            if bound is not None:
                replacement = self.build(rule.replace, bound, node)
                if isinstance(replacement, ast.Constant) and self.type_of(node) != "float":   # a * 0.0 of a vec3
                    replacement = self.call(self.type_of(node), [replacement], self.type_of(node), node)
                nir_only = rule.text == "a - a -> 0.0" and ast.dump(node.left) != ast.dump(node.right)
                if from_nir or nir_only:
                    for part in ast.walk(replacement):
                        if isinstance(part, (ast.Constant, ast.Call)):
                            setattr(part, _NIR, True)
                return replacement
        return None

    def folded_nir_constants(self, node):
        """`x op y` of two constants one of which only NIR knows, folded in float32 as nir_opt_constant_folding
        does (before nir_opt_algebraic sees it again)."""
        if not isinstance(node, ast.BinOp) or type(node.op) not in _FOLD:
            return None
        values = [_constant_value(side, self.builtin_name, {}) for side in (node.left, node.right)]
        if None in values:
            return None
        constant = self.new(ast.Constant(float(_FOLD[type(node.op)](*map(np.float32, values)))), "float", node)
        setattr(constant, _NIR, True)
        if self.type_of(node) != "float":
            constant = self.call(self.type_of(node), [constant], self.type_of(node), node)
            setattr(constant, _NIR, True)
        return constant

    def match(self, pattern, node, bound):
        """The variables bound by matching `pattern` at `node`, or None."""
        if isinstance(pattern, ast.Name) and pattern.id in _VARIABLES:
            if self.type_of(node) != self.matched_type:     # of the rewritten expression's type: a * 1.0 -> a
                return None
            if (pattern.id in _PRODUCTS) != self.is_product(node) and pattern.id in _PRODUCTS + _NOT_PRODUCTS:
                return None
            if pattern.id in bound:                         # one value (NIR: one SSA value, x*y being y*x)
                return bound if self.canonical(bound[pattern.id]) == self.canonical(node) else None
            return {**bound, pattern.id: node}
        if isinstance(node, ast.Name) and node.id in self.definitions and not isinstance(pattern, ast.Name) and \
                _constant(pattern) is None:                   # a local's value, seen through it as NIR does
            if self.type_of(node) != self.type_of(self.definitions[node.id]):
                return None
            if self.rule_needs_once and self.uses.get(node.id) != 1:
                return None
            return self.match(pattern, self.definitions[node.id], bound)
        if isinstance(pattern, ast.Name) and pattern.id in _CONSTANTS:
            value = _constant_value(node, self.builtin_name, self.constants)
            if value is None or (pattern.id in bound and bound[pattern.id] != value):
                return None
            return {**bound, pattern.id: value}
        value = _constant(pattern)
        if value is not None:
            return bound if _constant_value(node, self.builtin_name, self.constants) == value else None
        if isinstance(pattern, ast.BinOp):
            if not (isinstance(node, ast.BinOp) and type(node.op) is type(pattern.op)):
                return None
            left, right = node.left, node.right
            index = self.commutative.get(id(pattern))
            if index is not None and self.flips >> index & 1:     # this order of the operands (rewrite())
                left, right = right, left
            found = self.match(pattern.left, left, bound)
            return None if found is None else self.match(pattern.right, right, found)
        if isinstance(pattern, ast.UnaryOp):
            if not (isinstance(node, ast.UnaryOp) and type(node.op) is type(pattern.op)):
                return None
            return self.match(pattern.operand, node.operand, bound)
        if isinstance(pattern, ast.Call):
            if not (isinstance(node, ast.Call) and self.builtin_name(node) == pattern.func.id
                    and len(node.args) == len(pattern.args)):
                return None
            for sub_pattern, argument in zip(pattern.args, node.args):
                bound = self.match(sub_pattern, argument, bound)
                if bound is None:
                    return None
            return bound
        raise AssertionError(f"unsupported pattern {ast.dump(pattern)}")

    def build(self, template, bound, where):
        """The replacement of `where`: its new operations are of `where`'s type."""
        type_ = self.matched_type
        if isinstance(template, ast.Name) and template.id in _VARIABLES:
            return self.copy(bound[template.id])
        if isinstance(template, ast.Name) and template.id in _CONSTANTS:
            return self.new(ast.Constant(bound[template.id]), "float", where)
        if isinstance(template, ast.Constant):
            return self.new(ast.Constant(template.value), "float", where)
        if isinstance(template, ast.UnaryOp):
            return self.new(ast.UnaryOp(template.op, self.build(template.operand, bound, where)), type_, where)
        if isinstance(template, ast.BinOp):
            folded = _folded(template, bound)
            if folded is not None:
                return self.new(ast.Constant(folded), "float", where)
            return self.new(ast.BinOp(self.build(template.left, bound, where), template.op,
                                      self.build(template.right, bound, where)), type_, where)
        if isinstance(template, ast.Call):
            return self.call(template.func.id, [self.build(a, bound, where) for a in template.args], type_, where)
        raise AssertionError(f"unsupported replacement {ast.dump(template)}")


_FOLD = {ast.Add: lambda x, y: x + y, ast.Sub: lambda x, y: x - y, ast.Mult: lambda x, y: x * y}


def _expressions_by_block(statements, block=0, counter=None):
    """(block number, expression) for every expression of the statements, each block of statements (a body, an
    if's branches, a loop's body) numbered on its own; a condition belongs to the block around it."""
    counter = counter if counter is not None else [block]
    for statement in statements:
        for field, value in ast.iter_fields(statement):
            if isinstance(value, ast.expr):
                yield block, value
            elif isinstance(value, list) and value and isinstance(value[0], ast.stmt):
                counter[0] += 1
                yield from _expressions_by_block(value, counter[0], counter)


def _folded(template, bound):
    """K + C, K * C of bound constants, computed in float32 (as Mesa folds them), else None."""
    if isinstance(template.left, ast.Name) and isinstance(template.right, ast.Name) and \
            {template.left.id, template.right.id} <= set(_CONSTANTS) and type(template.op) in _FOLD:
        return float(_FOLD[type(template.op)](np.float32(bound[template.left.id]), np.float32(bound[template.right.id])))
    return None





def _number(value):
    """A module value as a constant: a float or int (not a bool), or a vector of one number repeated."""
    if isinstance(value, (bool, np.bool_)):
        return None
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, _Vec) and len(set(value._c)) == 1:
        return float(value._c[0])
    return None


def _constant(pattern):
    """The number a pattern node stands for (1.0, -1.0), else None."""
    if isinstance(pattern, ast.Constant) and isinstance(pattern.value, float):
        return pattern.value
    if isinstance(pattern, ast.UnaryOp) and isinstance(pattern.op, ast.USub):
        value = _constant(pattern.operand)
        return None if value is None else -value
    return None


def _constant_value(node, builtin_name, constants):
    """The value of a literal (1, 1.0, -1.0), of a name in `constants`, or of a vector constructor of one such
    value repeated, else None."""
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.Name):
        return constants.get(node.id)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _constant_value(node.operand, builtin_name, constants)
        return None if value is None else -value
    if isinstance(node, ast.Call) and builtin_name(node) in ("vec2", "vec3", "vec4") and node.args:
        values = {_constant_value(a, builtin_name, constants) for a in node.args}
        if len(values) == 1 and None not in values and (len(node.args) == 1 or len(node.args) == int(
                builtin_name(node)[-1])):
            return values.pop()
    return None

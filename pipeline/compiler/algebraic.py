"""Mesa's algebraic rewrites of float arithmetic, mirrored: before llvmpipe compiles a shader, Mesa rewrites
expressions whose value it may change (src/compiler/nir/nir_opt_algebraic.py, run on every GLSL shader; the
`~` rules are "inexact", allowed because GLSL arithmetic is not `precise`), so the emulator evaluates the
rewritten expression too. Each rule is declared once, below, as a pair of dialect expressions: `a`, `b` match
any expression of the rewritten expression's float type (scalar or vector), a number matches that constant (a literal, or a vector constructor of
equal literals: NIR sees a splat); `+` and `*` match either way round, as NIR's commutative ops do. Every rule
is checked against llvmpipe, expression by expression (tests/conformance/test_algebraic.py).

Only the written expression is searched: NIR also sees through locals (`y = sqrt(x); y * y` is its
`fsqrt(x) * fsqrt(x)`) and through the built-ins it expands (dot, length, mix...), which this does not.
The translator keeps the tree as written: Mesa rewrites the translation itself."""
import ast
from copy import deepcopy
from dataclasses import dataclass

from .builtins import BY_OBJECT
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
)
_VARIABLES = ("a", "b")
_COMMUTATIVE = (ast.Add, ast.Mult)


@dataclass(frozen=True)
class Rule:
    search: ast.expr
    replace: ast.expr
    text: str


def _parse(text):
    return ast.parse(text, mode="eval").body


COMPILED_RULES = tuple(Rule(_parse(search), _parse(replace), f"{search} -> {replace}") for search, replace in RULES)
# the built-ins the replacements call, which the rewritten code must reach under names of the pipeline's own
CALLED = sorted({node.func.id for rule in COMPILED_RULES for node in ast.walk(rule.replace)
                 if isinstance(node, ast.Call)})


_FLOAT_TYPES = ("float", "vec2", "vec3", "vec4")


class Algebraic(ast.NodeTransformer):
    """Applies RULES to a function's float expressions, innermost first, until none applies.
    `types` maps an expression's position to its type in every typing of the function (None where they differ);
    `builtin_name(call)` is the dialect built-in or vector constructor a call names (or None); `names` the
    pipeline's names for CALLED and the vector constructors."""

    def __init__(self, types, builtin_name, names):
        self.types, self.names = types, names
        own = {names[stem]: stem for stem in (*CALLED, "vec2", "vec3", "vec4")}       # the replacements' calls
        self.builtin_name = lambda call: own.get(getattr(call.func, "id", None)) or builtin_name(call)

    def type_of(self, node):
        return self.types.get(position(node)) if hasattr(node, "end_col_offset") else None

    def float_typed(self, node):
        return self.type_of(node) in _FLOAT_TYPES

    def visit(self, node):
        node = super().visit(node)
        if isinstance(node, ast.expr) and hasattr(node, "end_col_offset"):
            for _ in range(8):                         # a rewrite can enable another (exp2(log2) -> pow -> a * a)
                rewritten = self.rewrite(node)
                if rewritten is None:
                    break
                node = rewritten
        return node

    def rewrite(self, node):
        if not self.float_typed(node):
            return None
        self.matched_type = self.type_of(node)
        for rule in COMPILED_RULES:
            bound = self.match(rule.search, node, {})
            if bound is not None:
                replacement = self.build(rule.replace, bound, node)
                if isinstance(replacement, ast.Constant) and self.type_of(node) != "float":   # a * 0.0 of a vec3
                    constructor = ast.copy_location(ast.Name(self.names[self.type_of(node)], ast.Load()), node)
                    replacement = ast.copy_location(ast.Call(constructor, [replacement], []), node)
                return replacement
        return None

    def match(self, pattern, node, bound):
        """The variables bound by matching `pattern` at `node`, or None."""
        if isinstance(pattern, ast.Name) and pattern.id in _VARIABLES:
            if self.type_of(node) != self.matched_type:     # of the rewritten expression's type: a * 1.0 -> a
                return None
            if pattern.id in bound:
                return bound if ast.dump(bound[pattern.id]) == ast.dump(node) else None
            return {**bound, pattern.id: node}
        value = _constant(pattern)
        if value is not None:
            return bound if _constant_value(node, self.builtin_name) == value else None
        if isinstance(pattern, ast.BinOp):
            if not (isinstance(node, ast.BinOp) and type(node.op) is type(pattern.op)):
                return None
            orders = [(node.left, node.right)]
            if isinstance(pattern.op, _COMMUTATIVE):
                orders.append((node.right, node.left))
            for left, right in orders:
                found = self.match(pattern.left, left, bound)
                found = None if found is None else self.match(pattern.right, right, found)
                if found is not None:
                    return found
            return None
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
        """The replacement, each new node at the position of the expression it replaces (its type: the new nodes
        are float expressions, never among the positions the other passes rewrite)."""
        if isinstance(template, ast.Name) and template.id in _VARIABLES:
            return deepcopy(bound[template.id])
        if isinstance(template, ast.Constant):
            return ast.copy_location(ast.Constant(template.value), where)
        if isinstance(template, ast.UnaryOp):
            return ast.copy_location(ast.UnaryOp(template.op, self.build(template.operand, bound, where)), where)
        if isinstance(template, ast.BinOp):
            return ast.copy_location(ast.BinOp(self.build(template.left, bound, where), template.op,
                                               self.build(template.right, bound, where)), where)
        if isinstance(template, ast.Call):
            return ast.copy_location(ast.Call(ast.copy_location(ast.Name(self.names[template.func.id], ast.Load()), where),
                                              [self.build(a, bound, where) for a in template.args], []), where)
        raise AssertionError(f"unsupported replacement {ast.dump(template)}")


def _constant(pattern):
    """The number a pattern node stands for (1.0, -1.0), else None."""
    if isinstance(pattern, ast.Constant) and isinstance(pattern.value, float):
        return pattern.value
    if isinstance(pattern, ast.UnaryOp) and isinstance(pattern.op, ast.USub):
        value = _constant(pattern.operand)
        return None if value is None else -value
    return None


def _constant_value(node, builtin_name):
    """The value of a literal (1, 1.0, -1.0) or of a vector constructor of one literal repeated, else None."""
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _constant_value(node.operand, builtin_name)
        return None if value is None else -value
    if isinstance(node, ast.Call) and builtin_name(node) in ("vec2", "vec3", "vec4") and node.args:
        values = {_constant_value(a, builtin_name) for a in node.args}
        if len(values) == 1 and None not in values and (len(node.args) == 1 or len(node.args) == int(
                builtin_name(node)[-1])):
            return values.pop()
    return None

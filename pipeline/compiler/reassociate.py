"""GLSL's tree rebalancing of sums and products, applied to the shader's source (Mesa 22.3
src/compiler/glsl/opt_rebalance_tree.cpp, run by do_common_optimization before GLSL IR goes to NIR).

Mesa rewrites a chain of one reduction operator, e.g. `a + b + c + d` (((a + b) + c) + d), into a balanced
tree, (a + b) + (c + d): the leaves keep their order, the grouping does not (tree_to_vine, then
vine_to_tree, the Day-Stout-Warren algorithm). For float `+` and `*` that changes the rounding, so a sum of
many varyings differs from the left-to-right sum by an ulp now and then, and a colour right at a UNORM8
rounding boundary by one. The pass applies to an expression tree when (is_reduction):
  - every operator node in it is the same reduction operator (here `+` or `*`; integer and bitwise ones are
    exact either way), so a leaf is never itself an expression: variables, swizzles of variables, constants;
  - it holds at most one constant;
  - every operator node has the same GLSL type (`vec3 + f + g + h` qualifies, all nodes vec3; `f + g + v3 +
    w3` does not);
  - it has more than two operator nodes (four leaves or more);
  - no matrices, no array or struct dereferences (here: no subscripts).
The visitor enters expressions from the top: where a tree does not qualify, its operands are tried
(`a + b + c + d + e * f` rebalances `a + b + c + d`). `x op= y` is `x = x op (y)`. Types come from the
parameters' annotations and from assignments whose type is evident; a tree with a leaf of unknown type is
left as written (not known whether Mesa would rebalance it).

Not mirrored: Mesa grafts a temporary assigned and used once into its use before rebalancing
(do_tree_grafting), so `t = a + b; r = t + c + d` is rebalanced there as `a + b + c + d`; and
opt_algebraic simplifications (x * 1.0 -> x) can turn a mixed tree into a reduction."""
import ast

_REDUCTIONS = (ast.Add, ast.Mult)
_VECTORS = {"vec2": 2, "vec3": 3, "vec4": 4}
_SWIZZLE = set("xyzwrgbastpq")
_ANY = "constant"   # a literal: converted to the other operand's type when Mesa compiles it
_UNSET = "unset"    # a local whose assignments have not been typed yet


def _annotation_type(node):
    if isinstance(node, ast.Name):
        if node.id == "float":
            return ("float", 1)
        if node.id == "int":
            return ("int", 1)
        if node.id in _VECTORS:
            return ("float", _VECTORS[node.id])
    return None


class _Types:
    """Flow-insensitive types of the function's names: its annotated parameters, and locals whose every
    assignment has the same evident type."""

    def __init__(self, definition):
        self.known = {}
        arguments = definition.args
        for a in arguments.posonlyargs + arguments.args + arguments.kwonlyargs:
            t = _annotation_type(a.annotation) if a.annotation is not None else None
            self.known[a.arg] = t
        parameters = set(self.known)
        assigned = {}
        for node in ast.walk(definition):
            if isinstance(node, ast.Assign):
                targets, value = node.targets, node.value
            elif isinstance(node, ast.AnnAssign):
                targets, value = [node.target], node.value
                if isinstance(node.target, ast.Name):
                    assigned.setdefault(node.target.id, []).append(("annotation", node.annotation))
            elif isinstance(node, ast.AugAssign):
                targets, value = [node.target], ast.BinOp(node.target, node.op, node.value)
            elif isinstance(node, (ast.For, ast.comprehension, ast.NamedExpr)):
                targets, value = [node.target], None
            elif isinstance(node, ast.With):
                targets, value = [item.optional_vars for item in node.items if item.optional_vars is not None], None
            else:
                continue
            for target in targets:
                for name in ast.walk(target):
                    if isinstance(name, ast.Name):
                        plain = target is name and value is not None
                        assigned.setdefault(name.id, []).append(("value", value) if plain else ("unknown", None))
        for name in assigned:
            if name in parameters:
                self.known[name] = None   # a reassigned parameter: not worth following
        # locals: a fixed point from "not yet assigned", since one local's type may come from another's (or
        # its own: r = r * 0.5)
        pending = {n: v for n, v in assigned.items() if n not in parameters}
        for name in pending:
            self.known[name] = _UNSET
        changed = True
        while changed:
            changed = False
            for name, sources in pending.items():
                types = set()
                for kind, source in sources:
                    if kind == "annotation":
                        types.add(_annotation_type(source))
                    elif kind == "value" and isinstance(source, ast.Constant):
                        types.add({float: ("float", 1), int: ("int", 1)}.get(type(source.value)))
                    elif kind == "value":
                        types.add(self.of(source))
                    else:
                        types.add(None)
                types.discard(_UNSET)
                t = (types.pop() if len(types) == 1 else None) if types else _UNSET
                if t == _ANY:
                    t = None
                old = self.known[name]
                if t is _UNSET or t == old:
                    continue
                self.known[name] = t if old is _UNSET else None   # only up: unset, a type, not evident
                changed = True
        for name in pending:
            if self.known[name] is _UNSET:
                self.known[name] = None

    def of(self, node):
        """(base, size) of an expression, _ANY for a literal, None if not evident."""
        if isinstance(node, ast.Constant):
            return _ANY if type(node.value) in (int, float) else None
        if isinstance(node, ast.Name):
            return self.known.get(node.id)
        if isinstance(node, ast.Attribute):
            base = self.of(node.value)
            if base == _UNSET:
                return _UNSET
            if base in (None, _ANY) or base[1] == 1 or not set(node.attr) <= _SWIZZLE or len(node.attr) > 4:
                return None
            return (base[0], len(node.attr))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            return _annotation_type(node.func)
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            return self.of(node.operand)
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div)):
            return _combine(self.of(node.left), self.of(node.right))
        return None


def _combine(a, b):
    """GLSL's result type of a componentwise operator, None if not evident or not allowed."""
    if a is None or b is None:
        return None
    if a == _UNSET or b == _UNSET:
        other = b if a == _UNSET else a
        return _UNSET if other == _ANY else other
    if a == _ANY:
        return b
    if b == _ANY:
        return a
    if a[0] != b[0]:
        return None   # Mesa inserts a conversion (an expression): not a reduction
    if a[1] == b[1] or b[1] == 1:
        return a
    if a[1] == 1:
        return b
    return None


def _leaves(node, op, leaves, constants):
    """The tree's leaves in order if every operator node is `op` and every leaf a variable, a swizzle of one
    or a constant; None otherwise."""
    if isinstance(node, ast.BinOp):
        if type(node.op) is not op:
            return None
        if _leaves(node.left, op, leaves, constants) is None or _leaves(node.right, op, leaves, constants) is None:
            return None
        return leaves
    if isinstance(node, ast.Constant):
        constants.append(node)
    elif isinstance(node, ast.Attribute):
        inner = node.value
        while isinstance(inner, ast.Attribute):
            inner = inner.value
        if not isinstance(inner, ast.Name):
            return None
    elif not isinstance(node, ast.Name):
        return None
    leaves.append(node)
    return leaves


def _uniform_type(node, types):
    """The type shared by every operator node of the tree, None if they differ or one is not evident."""
    if not isinstance(node, ast.BinOp):
        return types.of(node)
    left, right = _uniform_type(node.left, types), _uniform_type(node.right, types)
    if (isinstance(node.left, ast.BinOp) and left is None) or (isinstance(node.right, ast.BinOp) and right is None):
        return None
    t = _combine(left, right)
    if t is None or t == _ANY:
        return None
    for child, child_type in ((node.left, left), (node.right, right)):
        if isinstance(child, ast.BinOp) and child_type != t:
            return None
    return t


# Day-Stout-Warren on Mesa's representation: a node is [left, right], a leaf anything else.
def _tree_to_vine(root):
    size, vine_tail, remainder = 0, root, root[1]
    while remainder is not None:
        remainder_left = remainder[0] if isinstance(remainder, list) and isinstance(remainder[0], list) else None
        if remainder_left is None:
            vine_tail = remainder
            remainder = remainder[1] if isinstance(remainder, list) else None
            size += 1
        else:
            remainder[0] = remainder_left[1]
            remainder_left[1] = remainder
            remainder = remainder_left
            vine_tail[1] = remainder_left
    return size


def _compression(root, count):
    scanner = root
    for _ in range(count):
        child = scanner[1]
        scanner[1] = child[1]
        scanner = scanner[1]
        child[1] = scanner[0]
        scanner[0] = child


def _vine_to_tree(root, size):
    n = size - 1
    m = n // 2
    while m > 0:
        _compression(root, m)
        n -= m + 1
        m = n // 2


def balanced_shape(shape):
    """Mesa's rebalancing (handle_expression) of a tree of [left, right] lists; leaves are kept as they are."""
    pseudo_root = [None, shape]
    _vine_to_tree(pseudo_root, _tree_to_vine(pseudo_root))
    return pseudo_root[1]


def _shape(node):
    return [_shape(node.left), _shape(node.right)] if isinstance(node, ast.BinOp) else node


def _rebuild(shape, op, where):
    if not isinstance(shape, list):
        return shape
    return ast.copy_location(ast.BinOp(_rebuild(shape[0], op, where), op(), _rebuild(shape[1], op, where)), where)


class Rebalance(ast.NodeTransformer):
    """The pass over one function definition (see the module docstring)."""

    def __init__(self, definition):
        self.types = _Types(definition)

    def _rebalanced(self, node):
        if not isinstance(node, ast.BinOp) or not isinstance(node.op, _REDUCTIONS):
            return None
        constants = []
        leaves = _leaves(node, type(node.op), [], constants)
        if leaves is None or len(leaves) < 4 or len(constants) > 1:
            return None
        if _uniform_type(node, self.types) is None:
            return None
        return _rebuild(balanced_shape(_shape(node)), type(node.op), node)

    def visit_BinOp(self, node):
        done = self._rebalanced(node)
        if done is not None:
            return done
        return self.generic_visit(node)

    def visit_AugAssign(self, node):
        if isinstance(node.target, ast.Name) and isinstance(node.op, _REDUCTIONS):
            whole = ast.copy_location(ast.BinOp(ast.Name(node.target.id, ast.Load()), type(node.op)(), node.value),
                                      node)
            done = self._rebalanced(whole)
            if done is not None:
                return ast.copy_location(ast.Assign([node.target], done), node)
        return self.generic_visit(node)

    def visit_FunctionDef(self, node):
        if getattr(self, "_entered", False):
            return node   # a nested function has its own names
        self._entered = True
        return self.generic_visit(node)


def rebalance(tree):
    """The module tree of one function definition, with Mesa's rebalancing applied."""
    definition = tree.body[0]
    return Rebalance(definition).visit(tree)

"""A shader's source rewritten with GLSL's semantics, for Numba and for debug mode alike: the int
expressions GLSL converts to float (typecheck.py) become float32(i); int operations take GLSL's 32-bit meaning
from shading/integer.py (llvmpipe's `/`, `%`, shifts, and wrap-around `+ - *`); float literals become
float32 and `float(x)` float32(x); sums and products of four terms or more are regrouped as Mesa's GLSL
compiler regroups them (reassociate.py). A fragment shader's outputs are padded to four components; for Numba,
its `discard()` becomes `return <zeros>, False` and every `return c` `return c, True`. The helper functions of the shader's file
are rewritten too. Line numbers are kept, so errors and debuggers point into the user's file.

An array `array(T, N)(a, b, ...)` is the tuple `(a, b, ...)`. A write to part of a vector, matrix or array
(`c.xz = v`, `c[i] = x`, `m[1][2] = x`, `lights[i].x = 0.5`, `c.x += 0.5`) becomes an assignment of the whole
value, rebuilt with that part replaced.

The rewritten code refers to objects of the pipeline's (float32, the vector and matrix constructors,
shading/integer.py's functions) and to temporaries, through names that appear nowhere in the shader's module,
chosen per module, so that no name of the user's can be taken.

The rewritten functions live in a module of their own, registered in sys.modules under a name the caller
derives from the program's contents: a cached kernel that inlines them rebuilds their Numba environment by
importing that module by name (numba/core/environment.py _rebuild_env), so the name must not depend on
where the user's file was, or on whether its module is in sys.modules at all."""
import ast
import builtins
import sys
from copy import deepcopy
from types import ModuleType

import numba
import numpy as np

from .. import glsl
from ..shading import integer
from ..shading.qualifiers import Discard
from ..shading import textures
from ..shading import types as shading_types
from ..shading.types import TYPES, _swizzle
from .interface import module_helpers, source_tree
from . import quads
from .algebraic import CALLED, Algebraic
from .errors import ShaderCompileError
from .builtins import BY_OBJECT
from .reassociate import rebalance
from .typecheck import position


def _names_in(namespace, functions):
    names = set(namespace)
    for function in functions:
        names.update(node.id for node in ast.walk(source_tree(function)) if isinstance(node, ast.Name))
        names.update(function.__code__.co_names)
    return names


def _fresh(stem, taken):
    name = stem
    while name in taken:
        name += "_"
    taken.add(name)
    return name


class _Float32Literals(ast.NodeTransformer):
    """GLSL literals are 32-bit: 0.5 -> float32(0.5); float(x) -> float32(x)."""

    def __init__(self, names):
        self.float32 = names["float32"]

    def visit_Constant(self, node):
        if type(node.value) is float:
            return _call(self.float32, [node], node)
        return node

    def visit_Call(self, node):
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id == "float":
            node.func = ast.copy_location(ast.Name(self.float32, ast.Load()), node.func)
        return node


class _GlslSemantics(ast.NodeTransformer):
    """Where Python and GLSL differ on the same spelling, GLSL's meaning, as typecheck.py found the types: an
    int converted to float -> float32(i); an int `a // b` -> int_divide(a, b), `a % b` -> int_remainder(a, b),
    `a //= b` -> `a = int_divide(a, b)` (shading/integer.py)."""

    def __init__(self, names, types):
        self.names, self.conversions, self.integer_operations = names, types.conversions, types.integer_operations
        self.written, self.arrays, self.structs, self.casts = types.written, types.arrays, types.structs, types.casts

    def visit(self, node):
        node = super().visit(node)
        if isinstance(node, ast.expr) and hasattr(node, "end_col_offset") and position(node) in self.conversions:
            to = self.conversions[position(node)]
            return _call(self.names["float32" if to == "float" else to], [node], node)
        return node

    def _integer_operation(self, op, left, right, where):
        """GLSL's meaning of a scalar int or uint operation (shading/integer.py)."""
        kind = self.integer_operations[position(where)]
        function = _INTEGER_FUNCTIONS[kind].get(type(op))
        if function is not None:
            return _call(self.names[function], [left, right], where)
        return _call(self.names[f"{kind}_wrap"], [ast.copy_location(ast.BinOp(left, op, right), where)], where)

    def visit_Call(self, node):
        self.generic_visit(node)
        if position(node) in self.arrays:              # array(T, N)(a, b, ...): the tuple (a, b, ...)
            return ast.copy_location(ast.Tuple(node.args, ast.Load()), node)
        if position(node) in self.casts:               # int(x), uint(x): GLSL's conversion
            return _call(self.names[self.casts[position(node)]], node.args, node)
        return node

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if position(node) in self.integer_operations:
            return self._integer_operation(node.op, node.left, node.right, node)
        return node

    def visit_UnaryOp(self, node):
        self.generic_visit(node)
        if position(node) in self.integer_operations:
            return _call(self.names[f"{self.integer_operations[position(node)]}_wrap"], [node], node)
        return node

    def visit_AugAssign(self, node):
        self.generic_visit(node)
        target = node.target
        if position(node) in self.integer_operations:
            value = self._integer_operation(node.op, _load(target), node.value, node)
        elif isinstance(target, ast.Name):
            return node
        else:
            value = ast.copy_location(ast.BinOp(_load(target), node.op, node.value), node)
        return self.visit_Assign(ast.copy_location(ast.Assign([target], value), node), visited=True)

    def visit_Assign(self, node, visited=False):
        """`c.xz = v`, `c[i] = x`, `m[j][i] = x`: the vector or matrix rebuilt with the part replaced and
        assigned whole (GLSL 5.8: writes to components), the value and a computed index read once."""
        if not visited:
            self.generic_visit(node)
        target = node.targets[0]
        if not isinstance(target, (ast.Attribute, ast.Subscript)):
            return node
        statements = []
        value = self._once(node.value, statements, node)
        while not isinstance(target, ast.Name):
            base_type = self.written[position(target.value)]
            if base_type in self.structs:                      # light.pos = ...: Light(..., light.colour)
                members = [name for name, _ in self.structs[base_type].glsl_members]
                parts = [value if name == target.attr else ast.Attribute(_load(target.value), name, ast.Load())
                         for name in members]
                value = _call(self.names[f"struct {base_type}"], parts, node)
                target = target.value
                continue
            array = shading_types.array_parts(base_type)
            size = array[1] if array else int(base_type[-1])
            parts = [ast.Subscript(_load(target.value), ast.Constant(i), ast.Load()) for i in range(size)]
            if isinstance(target, ast.Attribute):
                indices = _swizzle(target.attr, size)
                for k, i in enumerate(indices):
                    parts[i] = value if len(indices) == 1 else ast.Subscript(value, ast.Constant(k), ast.Load())
            else:
                index = self._once(target.slice, statements, node)
                for i in range(size):
                    choose = ast.Compare(index, [ast.Eq()], [ast.Constant(i)])
                    parts[i] = value if isinstance(index, ast.Constant) and index.value == i else \
                        parts[i] if isinstance(index, ast.Constant) else ast.IfExp(choose, value, parts[i])
            value = ast.Tuple(parts, ast.Load()) if array else _call(self.names[base_type], parts, node)
            target = target.value
        statements.append(ast.Assign([ast.Name(target.id, ast.Store())], value))
        return [ast.copy_location(statement, node) for statement in statements]

    def _once(self, expression, statements, where):
        """The expression, or a temporary holding it when the rebuilt value would read it more than once."""
        if isinstance(expression, (ast.Name, ast.Constant)):
            return expression
        name = self.names.temporary()
        statements.append(ast.copy_location(ast.Assign([ast.Name(name, ast.Store())], expression), where))
        return ast.Name(name, ast.Load())


_INTEGER_FUNCTIONS = {
    "int": {ast.FloorDiv: "int_divide", ast.Mod: "int_remainder", ast.LShift: "shift_left", ast.RShift: "shift_right"},
    "uint": {ast.FloorDiv: "uint_divide", ast.Mod: "uint_remainder", ast.LShift: "uint_shift_left",
             ast.RShift: "uint_shift_right"}}


class _DiscardToReturn(ast.NodeTransformer):
    """Fragment shaders: `discard()` -> `return <zero outputs>, False`; `return c` -> `return c, True`."""

    def __init__(self, nothing):
        self.nothing = nothing      # the expression of the outputs' zeros
        self._inside = False

    def visit_FunctionDef(self, node):
        if self._inside:
            return node  # nested functions keep their own returns
        self._inside = True
        self.generic_visit(node)
        return node

    def visit_Expr(self, node):
        call = node.value
        if isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "discard":
            dead = ast.Tuple([deepcopy(self.nothing), ast.Constant(False)], ast.Load())
            return ast.copy_location(ast.Return(dead), node)
        return node

    def visit_Return(self, node):
        value = node.value if node.value is not None else ast.Constant(None)
        return ast.copy_location(ast.Return(ast.Tuple([value, ast.Constant(True)], ast.Load())), node)


def _load(target):
    """An assignment target as an expression that reads it."""
    copy = deepcopy(target)
    for node in ast.walk(copy):
        if hasattr(node, "ctx"):
            node.ctx = ast.Load()
    return copy


def _call(name, arguments, where):
    return ast.copy_location(ast.Call(ast.Name(name, ast.Load()), arguments, []), where)


class _PipelineNames:
    """The names the rewritten code binds the pipeline's objects to, and its temporaries: none of them appears
    in the shader's module."""
    OBJECTS = {"float32": np.float32, **{name: getattr(integer, name) for name in integer.__all__},
               **{name: cls for name, cls in shading_types.TYPES.items() if name not in shading_types.SCALAR_TYPES},
               **{name: getattr(glsl, name) for name in CALLED},      # the built-ins algebraic.py's rules call
               **{name: getattr(textures, name) for name in ("quad_rho2", "quad_texture", "quad_texture_biased",
                                                             "projected")}, "abs": glsl.abs}          # quads.py's

    def __init__(self, namespace, functions, structs):
        self.taken = _names_in(namespace, functions)
        self.objects = {**self.OBJECTS, **{f"struct {name}": cls for name, cls in structs.items()}}
        self.names = {stem: _fresh(f"pipeline_{stem.replace(' ', '_')}", self.taken) for stem in self.objects}

    def __getitem__(self, stem):
        return self.names[stem]

    def temporary(self):
        return _fresh("pipeline_part", self.taken)

    def fresh(self, stem):
        """A name of the pipeline's own for a variable it makes (quads.py's per-lane ones)."""
        return _fresh(f"pipeline_{stem}", self.taken)

    def bind(self, namespace):
        namespace.update({self.names[stem]: value for stem, value in self.objects.items()})


def _rewritten(function, kind, names, types, namespace, compiled):
    """The function compiled from its source with GLSL's semantics (the module docstring), in `namespace`:
    for Numba (`compiled`: uniforms passed by position, a fragment shader returning (colour, alive)), or as
    plain Python for debug mode (same file and lines, so a debugger still stops in the user's file)."""
    tree = Algebraic(types.expression_types(function), _builtin_names(function), names,
                     function.__globals__).visit(source_tree(function))
    tree = _GlslSemantics(names, types).visit(tree)
    if kind == "fragment":
        _pad_colour(tree.body[0], types.shader.returns, names)
    tree = _Float32Literals(names).visit(rebalance(tree))
    if kind == "fragment" and quads.needs_quads(types.builtins_called):
        tree.body[0] = _quad_shader(tree.body[0], function, names, types)
        kind = "quad fragment"        # returns each lane's (colour, alive) itself
    elif kind == "quad helper":
        tree.body[0] = _quad_shader(tree.body[0], function, names, types, helper=True)
    if compiled:
        arguments = tree.body[0].args
        arguments.args += arguments.kwonlyargs  # uniforms: positional after the inputs (Numba binds keyword-only
        arguments.kwonlyargs, arguments.kw_defaults = [], []  # parameters unreliably)
        if kind == "fragment":
            nothing = _Zeros(names, types.structs).of(padded_returns(types.shader.returns))
            tree = _DiscardToReturn(nothing).visit(tree)
    ast.fix_missing_locations(tree)
    local = {}
    exec(compile(tree, function.__code__.co_filename, "exec"), namespace, local)
    return local[function.__name__]


def padded_colour_type(type_name):
    """The four-component type an output of `type_name` is written as: vec4, ivec4 or uvec4."""
    return {"float": "vec4", "int": "ivec4", "uint": "uvec4"}[shading_types.component_type(type_name)]


def padded_returns(returns):
    """A fragment shader's return type (one type, or a tuple of its outputs') with every output padded."""
    return tuple(map(padded_colour_type, returns)) if isinstance(returns, tuple) else padded_colour_type(returns)


def _pad_colour(definition, returns, names):
    """Each output a fragment shader returns (a float, int or uint scalar or vector) as the four components
    the stage writes, the others 0."""
    outputs = returns if isinstance(returns, tuple) else (returns,)

    def padded(value, type_name):
        missing = 4 - shading_types.vector_size(type_name)
        if not missing:
            return value
        zero = ast.Constant(0.0 if shading_types.component_type(type_name) == "float" else 0)
        return ast.copy_location(ast.Call(ast.Name(names[padded_colour_type(type_name)], ast.Load()),
                                          [value] + [zero] * missing, []), value)

    for node in _own_nodes(definition):
        if isinstance(node, ast.Return) and node.value is not None:
            if isinstance(returns, tuple):
                node.value.elts = [padded(v, t) for v, t in zip(node.value.elts, outputs)]
            else:
                node.value = padded(node.value, returns)


def _own_nodes(definition):
    """The nodes of a function, not of the functions defined in it."""
    stack = list(definition.body)
    while stack:
        node = stack.pop()
        yield node
        stack += [child for child in ast.iter_child_nodes(node) if not isinstance(child, (ast.FunctionDef,
                                                                                        ast.Lambda))]


def _cross_lane_helpers(types):
    """The helpers that make cross-lane calls (quads.CROSS_LANE), themselves or through the helpers they call."""
    found = {h.function for h in types.helpers if h.builtins_called & set(quads.CROSS_LANE)}
    grown = True
    while grown:
        grown = False
        for helper in types.helpers:
            if helper.function not in found and any(c.function in found for c in helper.calls.values()):
                found.add(helper.function)
                grown = True
    return found


def _quad_shader(definition, function, names, types, helper=False):
    """The fragment shader, or one of its helpers, in lockstep over a 2x2 quad (quads.py)."""
    from .errors import located
    from .interface import describe
    builtin_name = _builtin_names(function)
    in_lockstep = _cross_lane_helpers(types)

    def cross_lane(call):
        name = builtin_name(call)
        if name in quads.CROSS_LANE:
            return name
        target = function.__globals__.get(call.func.id) if isinstance(call.func, ast.Name) else None
        return quads.HELPER if target in in_lockstep else None

    kind = "helper" if helper else "fragment"
    error = lambda line, reason: ShaderCompileError(located(function, line, kind, reason))
    zero = _Zeros(names, types.structs)
    if not helper:
        inputs = [v.name for v in describe(function, "fragment").inputs]
        return quads.QuadShader(definition, inputs, types.shader.variables, zero.of, cross_lane, names,
                                error, returns=padded_returns(types.shader.returns)).rewrite()
    instances = [h for h in types.helpers if h.function is function]
    if any((h.variables, h.returns) != (instances[0].variables, instances[0].returns) for h in instances):
        raise error(definition.lineno, f"helper {function.__name__} is called with arguments of different types, "
                                       "and calls derivatives or texture(): give it one signature")
    inputs = [name for name, _ in instances[0].parameters]
    return quads.QuadShader(definition, inputs, instances[0].variables, zero.of, cross_lane, names, error,
                            returns=instances[0].returns, helper=True).rewrite()


class _Zeros:
    """The zero value of a shader type, as an expression: what quads.py starts each lane's locals with."""

    def __init__(self, names, structs):
        self.names, self.structs = names, structs

    def of(self, type_name):
        if isinstance(type_name, tuple):              # a fragment shader's several outputs
            return ast.Tuple([self.of(t) for t in type_name], ast.Load())
        call = lambda name, *arguments: ast.Call(ast.Name(self.names[name], ast.Load()), list(arguments), [])
        float_zero = call("float32", ast.Constant(0.0))
        parts = shading_types.array_parts(type_name)
        if parts is not None:
            return ast.Tuple([self.of(parts[0]) for _ in range(parts[1])], ast.Load())
        if type_name in self.structs:
            return call(f"struct {type_name}", *(self.of(t) for _, t in self.structs[type_name].glsl_members))
        component = shading_types.component_type(type_name)
        scalar = {"float": float_zero, "int": ast.Constant(0), "bool": ast.Constant(False),
                  "uint": call("uint_wrap", ast.Constant(0))}[component]
        if type_name in shading_types.SCALAR_TYPES:
            return scalar
        return call(type_name, float_zero if component == "float" else
                    ast.Constant(False) if component == "bool" else ast.Constant(0))


def _builtin_names(function):
    """The dialect built-in or vector constructor a call names, as the function's module resolves it, else None."""
    def name(call):
        if not isinstance(call.func, ast.Name):
            return None
        target = function.__globals__.get(call.func.id, getattr(builtins, call.func.id, None))
        builtin = BY_OBJECT.get(id(target))
        return builtin.name if builtin is not None else shading_types.type_name_of(target) \
            if isinstance(target, type) else None
    return name


def _as_glsl_constant(value):
    """A module float, or a module array's, as the shader reads it: a float32, as GLSL's constant is (a Python float
    would make Numba's arithmetic float64)."""
    if type(value) is tuple:
        return tuple(_as_glsl_constant(v) for v in value)
    return np.float32(value) if isinstance(value, (float, np.float64)) else value


def _namespace(function, kind, types, compiled, namespace):
    """The shader's module copied into `namespace` with the pipeline's names bound and the helpers it calls
    rewritten; returns the rewritten shader."""
    called = {helper.function for helper in types.helpers}
    helpers = {name: helper for name, helper in module_helpers(function).items() if helper in called}
    namespace.update({k: _as_glsl_constant(v) for k, v in function.__globals__.items()
                      if k not in ("__name__", "__spec__", "__loader__")})
    names = _PipelineNames(namespace, [function, *helpers.values()], types.structs)
    names.bind(namespace)
    jit = numba.njit(error_model="numpy") if compiled else (lambda f: f)
    in_lockstep = _cross_lane_helpers(types) if kind == "fragment" else set()
    for name, helper in helpers.items():
        namespace[name] = jit(_rewritten(helper, "quad helper" if helper in in_lockstep else "helper", names, types,
                                         namespace, compiled))
    return jit(_rewritten(function, kind, names, types, namespace, compiled))


def transform(function, kind, module_name, types):
    """The shader rewritten for compilation (see the module docstring), as a Numba dispatcher whose globals
    are the module `module_name`: a copy of the shader's module with its helpers compiled. `types` is the
    shader's typecheck.ShaderTypes."""
    module = ModuleType(module_name)
    sys.modules[module_name] = module
    return _namespace(function, kind, types, True, module.__dict__)


def python_shader(interface, types):
    """The shader as plain Python (debug mode), rewritten as the compiled one is, with the calling convention
    of the transformed one: inputs then uniforms by position, and a fragment shader returning (colour,
    alive). A closure runs as written (its free variables cannot be rebound)."""
    function = interface.function
    if not function.__code__.co_freevars:
        function = _namespace(function, interface.kind, types, False, {})
    in_quads = interface.kind == "fragment" and quads.needs_quads(types.builtins_called)
    n_inputs = len(interface.inputs) * (quads.LANES if in_quads else 1)
    names = [v.name for v in interface.uniforms]

    def call(args):
        with np.errstate(all="ignore"):       # float32 overflow, NaN casts: values, as in compiled code
            return function(*args[:n_inputs], **dict(zip(names, args[n_inputs:])))

    if in_quads:                              # each lane's (colour, alive), discard included
        return lambda *args: call(args)
    if interface.kind == "fragment":
        returns = padded_returns(interface.returns)
        nothing = tuple(TYPES[t](0) for t in returns) if isinstance(returns, tuple) else TYPES[returns](0)

        def fragment(*args):
            try:
                return call(args), True
            except Discard:
                return nothing, False
        return fragment
    return lambda *args: call(args)

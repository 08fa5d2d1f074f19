"""A shader's source rewritten for Numba, with GLSL's semantics: the int expressions GLSL converts to float
(typecheck.py) become float32(i), float literals float32 and `float(x)`
float32(x); sums and products of four terms or more are regrouped as Mesa's GLSL compiler regroups them
(reassociate.py); in a fragment shader `discard()` becomes `return vec4(0.0), False` and every `return c`
`return c, True`. Helper functions of the shader's file are rewritten too, and compiled with it. Line
numbers are kept, so errors point into the user's file.

The rewritten code refers to two objects of the pipeline's (float32 and vec4). They are bound to names that
appear nowhere in the shader's module, chosen per module, so that no name of the user's can be taken.

The rewritten functions live in a module of their own, registered in sys.modules under a name the caller
derives from the program's contents: a cached kernel that inlines them rebuilds their Numba environment by
importing that module by name (numba/core/environment.py _rebuild_env), so the name must not depend on
where the user's file was, or on whether its module is in sys.modules at all."""
import ast
import sys
import types

import numba
import numpy as np

from ..shading.qualifiers import Discard
from ..shading.types import vec4
from .interface import module_helpers, reachable, source_tree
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

    def __init__(self, float32_name):
        self.float32_name = float32_name

    def visit_Constant(self, node):
        if type(node.value) is float:
            return ast.copy_location(ast.Call(ast.Name(self.float32_name, ast.Load()), [node], []), node)
        return node

    def visit_Call(self, node):
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id == "float":
            node.func = ast.copy_location(ast.Name(self.float32_name, ast.Load()), node.func)
        return node


class _IntToFloat(ast.NodeTransformer):
    """GLSL's implicit int -> float conversions (found by typecheck.py) made explicit: i -> float32(i)."""

    def __init__(self, float32_name, conversions):
        self.float32_name, self.conversions = float32_name, conversions

    def visit(self, node):
        node = super().visit(node)
        if isinstance(node, ast.expr) and hasattr(node, "end_col_offset") and position(node) in self.conversions:
            return ast.copy_location(ast.Call(ast.Name(self.float32_name, ast.Load()), [node], []), node)
        return node


class _DiscardToReturn(ast.NodeTransformer):
    """Fragment shaders: `discard()` -> `return vec4(0.0), False`; `return c` -> `return c, True`."""

    def __init__(self, float32_name, vec4_name):
        self.float32_name, self.vec4_name = float32_name, vec4_name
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
            zero = ast.Call(ast.Name(self.float32_name, ast.Load()), [ast.Constant(0.0)], [])
            dead = ast.Tuple([ast.Call(ast.Name(self.vec4_name, ast.Load()), [zero], []), ast.Constant(False)],
                             ast.Load())
            return ast.copy_location(ast.Return(dead), node)
        return node

    def visit_Return(self, node):
        value = node.value if node.value is not None else ast.Constant(None)
        return ast.copy_location(ast.Return(ast.Tuple([value, ast.Constant(True)], ast.Load())), node)


def transform(function, kind, module_name, conversions):
    """The shader rewritten for compilation (see the module docstring), as a Numba dispatcher whose globals
    are the module `module_name`: a copy of the shader's module with its helpers compiled. `conversions` are
    the positions of the int expressions GLSL converts to float (typecheck.ShaderTypes.conversions)."""
    helpers = module_helpers(function)
    module = types.ModuleType(module_name)
    namespace = module.__dict__
    namespace.update({k: v for k, v in function.__globals__.items() if k not in ("__name__", "__spec__", "__loader__")})
    taken = _names_in(namespace, [function, *helpers.values()])
    float32_name, vec4_name = _fresh("float32_literal", taken), _fresh("discarded_color", taken)
    namespace.update({float32_name: np.float32, vec4_name: vec4})
    sys.modules[module_name] = module
    for name, helper in helpers.items():
        namespace[name] = _compile(helper, "helper", namespace, float32_name, vec4_name, conversions)
    return _compile(function, kind, namespace, float32_name, vec4_name, conversions)


def _compile(function, kind, namespace, float32_name, vec4_name, conversions):
    tree = _IntToFloat(float32_name, conversions).visit(source_tree(function))
    tree = _Float32Literals(float32_name).visit(rebalance(tree))
    arguments = tree.body[0].args
    arguments.args += arguments.kwonlyargs  # uniforms: positional after the inputs (Numba binds keyword-only
    arguments.kwonlyargs, arguments.kw_defaults = [], []  # parameters unreliably)
    if kind == "fragment":
        tree = _DiscardToReturn(float32_name, vec4_name).visit(tree)
    ast.fix_missing_locations(tree)
    local = {}
    exec(compile(tree, function.__code__.co_filename, "exec"), namespace, local)
    return numba.njit(error_model="numpy")(local[function.__name__])


def _regrouped(function):
    """The function as plain Python with its sums and products grouped as Mesa groups them: itself when that
    changes nothing in it or the helpers it calls, else copies compiled from the regrouped source (same
    file and lines, so a debugger still stops in the user's file). A closure is kept as written."""
    helpers = module_helpers(function)
    trees, changed = {}, False
    for called in reachable(function, helpers):
        tree = source_tree(called)
        before = ast.dump(tree)
        trees[called] = rebalance(tree)
        changed |= ast.dump(trees[called]) != before
    if not changed or function.__code__.co_freevars:
        return function
    namespace = dict(function.__globals__)
    for called, tree in trees.items():
        local = {}
        exec(compile(ast.fix_missing_locations(tree), called.__code__.co_filename, "exec"), namespace, local)
        namespace[called.__name__] = local[called.__name__]
    return namespace[function.__name__]


def python_shader(interface):
    """The shader as plain Python (debug mode), with the calling convention of the transformed one:
    inputs then uniforms by position, and a fragment shader returning (colour, alive)."""
    function = _regrouped(interface.function)
    n_inputs = len(interface.inputs)
    names = [v.name for v in interface.uniforms]

    def call(args):
        return function(*args[:n_inputs], **dict(zip(names, args[n_inputs:])))

    if interface.kind == "fragment":
        def fragment(*args):
            try:
                return call(args), True
            except Discard:
                return vec4(0.0), False
        return fragment
    return lambda *args: call(args)

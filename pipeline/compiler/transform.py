"""A shader's source rewritten for Numba, with GLSL's semantics: float literals become float32 and `float(x)`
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
import builtins
import sys
import types

import numba
import numpy as np

from ..shading.qualifiers import Discard
from ..shading.types import vec4
from .errors import ShaderCompileError, located
from .interface import source_tree
from .reassociate import rebalance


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


def module_helpers(function):
    """Plain functions of the shader's own file that it may call: they are compiled alongside it."""
    filename = function.__code__.co_filename
    return {name: value for name, value in function.__globals__.items()
            if isinstance(value, types.FunctionType) and value is not function
            and value.__code__.co_filename == filename}


def check_source(interface):
    """What GLSL forbids and Numba would compile wrongly or report without a line: recursion, and names
    defined nowhere, in the shader and the helpers it calls."""
    refuse_recursion(interface)
    helpers = module_helpers(interface.function)
    for called in _reachable(interface.function, helpers):
        kind = interface.kind if called is interface.function else "helper"
        _refuse_undefined_names(called, kind, called.__globals__)


def refuse_recursion(interface):
    """GLSL forbids recursion, even static (GLSL 3.30 section 6.1: no cycle in the static call graph). Numba
    compiles some recursion, but a call into another overload of a function still being compiled becomes a
    call through a `.numba.unresolved$...` pointer that only the compiling process fills in
    (numba/core/codegen.py RuntimeLinker): the on-disk cache keeps the code and not the pointer, so a warm
    start called address 0 (issue 13). So a cycle among the shader and its helpers is a compile error."""
    functions = {name: value for name, value in interface.function.__globals__.items()
                 if value is interface.function}
    functions.update(module_helpers(interface.function))
    path, done = [interface.function], set()

    def visit(function):
        calls = [(functions[node.func.id], node.lineno) for node in ast.walk(source_tree(function))
                 if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in functions]
        for callee, line in calls:
            if callee in done:
                continue
            if callee in path:
                cycle = [f.__name__ for f in path[path.index(callee):]] + [callee.__name__]
                kind = interface.kind if function is interface.function else "helper"
                raise ShaderCompileError(located(function, line, kind, "recursion is not allowed in a shader "
                                                 f"({' -> '.join(cycle)})"))
            path.append(callee)
            visit(callee)
            path.pop()
        done.add(function)

    visit(interface.function)


def transform(function, kind, module_name):
    """The shader rewritten for compilation (see the module docstring), as a Numba dispatcher whose globals
    are the module `module_name`: a copy of the shader's module with its helpers compiled."""
    helpers = module_helpers(function)
    module = types.ModuleType(module_name)
    namespace = module.__dict__
    namespace.update({k: v for k, v in function.__globals__.items() if k not in ("__name__", "__spec__", "__loader__")})
    taken = _names_in(namespace, [function, *helpers.values()])
    float32_name, vec4_name = _fresh("float32_literal", taken), _fresh("discarded_color", taken)
    namespace.update({float32_name: np.float32, vec4_name: vec4})
    sys.modules[module_name] = module
    for name, helper in helpers.items():
        namespace[name] = _compile(helper, "helper", namespace, float32_name, vec4_name)
    return _compile(function, kind, namespace, float32_name, vec4_name)


def _reachable(function, helpers):
    """The function and the helpers it calls, directly or not."""
    found, pending = [], [function]
    while pending:
        current = pending.pop()
        if current not in found:
            found.append(current)
            pending += [helpers[n.func.id] for n in ast.walk(source_tree(current))
                        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in helpers]
    return found


def _refuse_undefined_names(function, kind, namespace):
    """A name the function reads that is neither its own, nor its module's, nor a Python built-in: reported
    here with its line (Numba's NameError has none)."""
    tree = source_tree(function)
    own = {a.arg for node in ast.walk(tree) if isinstance(node, ast.arguments)
           for a in node.args + node.kwonlyargs + node.posonlyargs}
    own |= {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and not isinstance(n.ctx, ast.Load)}
    own |= set(function.__code__.co_freevars)
    for node in ast.walk(tree):
        if (isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id not in own
                and node.id not in namespace and not hasattr(builtins, node.id)):
            raise ShaderCompileError(located(function, node.lineno, kind, f"name {node.id!r} is not defined"))


def _compile(function, kind, namespace, float32_name, vec4_name):
    tree = _Float32Literals(float32_name).visit(rebalance(source_tree(function)))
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
    for called in _reachable(function, helpers):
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

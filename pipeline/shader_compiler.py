"""From Python shader functions to compiled stage loops.

1. `describe` reads a shader's interface from its signature: positional parameters are inputs (vertex
   attributes, or varyings for a fragment shader, or the built-ins gl_VertexID, gl_InstanceID,
   gl_FragCoord, gl_FrontFacing), keyword-only parameters are uniforms, and a vertex shader's return
   annotation names its varyings, e.g. `-> {"v_color": vec3, "v_id": flat(vec2)}`; it returns
   (gl_Position, *varyings) in that order. A fragment shader returns the colour (vec4).
2. `transform` rewrites the source for Numba (GLSL semantics): float literals become float32 and
   `float(x)` float32(x); in a fragment shader `discard()` becomes `return vec4(0.0), False` and every
   `return c` becomes `return c, True`. Helper functions of the shader's module are transformed too.
   Line numbers are kept, so errors point into the user's file.
3. `compile_program` generates one real Python module per program (vertex loop + fragment loop, see
   vertex_stage.py and fragment_stage.py), named by a hash of everything it depends on, and imports it:
   Numba's on-disk cache then makes a second run compile nothing (numba-notes.md: exec'd code and
   closures defeat the cache, a module file does not).
"""
import ast
import hashlib
import importlib.util
import inspect
import linecache
import os
import re
import sys
import textwrap
import types
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numba
import numpy as np

from . import glsl
from .dialect import Discard, Qualified

VERTEX_BUILTINS = {"gl_VertexID": "int", "gl_InstanceID": "int"}
FRAGMENT_BUILTINS = {"gl_FragCoord": "vec4", "gl_FrontFacing": "bool"}
INTERPOLATION_MODES = {"smooth": 0, "flat": 1, "noperspective": 2}  # clipping.SMOOTH, FLAT, NOPERSPECTIVE
_PYTHON_TYPES = {float: "float", int: "int", bool: "bool"}


_CHEAP_CALLS = {"vec2", "vec3", "vec4", "mat2", "mat3", "mat4", "float", "dot", "cross", "mix", "clamp", "min",
                "max", "abs", "floor", "ceil", "fract", "step", "sign", "mod"}


class ShaderCompileError(Exception):
    """A shader that cannot be compiled or linked; the message names the file, line and problem."""


@dataclass
class Variable:
    name: str
    type: str                 # GLSL type name: "float", "vec3", "mat4", "int", "bool"
    interpolation: str = "smooth"

    @property
    def size(self):
        return 1 if self.type in ("float", "int", "bool") else glsl.TYPES[self.type].size


@dataclass
class ShaderInterface:
    function: types.FunctionType
    kind: str                                           # "vertex" or "fragment"
    inputs: list = field(default_factory=list)          # Variables, in parameter order (incl. built-ins)
    uniforms: list = field(default_factory=list)        # Variables
    outputs: list = field(default_factory=list)         # vertex: the varyings after gl_Position

    @property
    def straight_line(self):
        """No branches, loops, discard, helper calls or transcendental built-ins: cheap, uniform arithmetic
        that LLVM vectorizes when the shader runs over a whole span (see fragment_stage)."""
        tree = _source_tree(self.function)
        for node in ast.walk(tree.body[0]):
            if isinstance(node, (ast.If, ast.IfExp, ast.For, ast.While, ast.BoolOp)):
                return False
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id not in _CHEAP_CALLS:
                return False
        return True

    @property
    def location(self):
        code = self.function.__code__
        return f"{code.co_filename}:{code.co_firstlineno}"


def _type_name(annotation, where):
    if isinstance(annotation, Qualified):
        raise ShaderCompileError(f"{where}: an interpolation qualifier belongs on the vertex shader's outputs")
    if annotation in _PYTHON_TYPES:
        return _PYTHON_TYPES[annotation]
    for name, glsl_type in glsl.TYPES.items():
        if annotation is glsl_type:
            return name
    raise ShaderCompileError(f"{where}: {annotation!r} is not a shader type "
                             f"(use float, int, bool, {', '.join(n for n in glsl.TYPES if n != 'float')})")


def describe(function, kind):
    """The interface of a vertex or fragment shader function."""
    if not isinstance(function, types.FunctionType):
        raise ShaderCompileError(f"the {kind} shader must be a Python function, not {type(function).__name__}"
                                 " (GLSL source goes to a moderngl context; see pipeline.scene.program_pair)")
    interface = ShaderInterface(function, kind)
    where = f"{kind} shader {function.__qualname__} ({interface.location})"
    try:
        annotations = inspect.get_annotations(function, eval_str=True)
    except Exception as error:
        raise ShaderCompileError(f"{where}: cannot evaluate its annotations: {error}") from None
    builtins = VERTEX_BUILTINS if kind == "vertex" else FRAGMENT_BUILTINS
    for parameter in inspect.signature(function).parameters.values():
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
            raise ShaderCompileError(f"{where}: *args and **kwargs are not allowed in a shader")
        if parameter.name in builtins:
            interface.inputs.append(Variable(parameter.name, builtins[parameter.name]))
            continue
        if parameter.name not in annotations:
            raise ShaderCompileError(f"{where}: parameter {parameter.name!r} needs a type annotation")
        variable = Variable(parameter.name, _type_name(annotations[parameter.name], f"{where}, {parameter.name}"))
        if parameter.kind == parameter.KEYWORD_ONLY:
            interface.uniforms.append(variable)
        else:
            interface.inputs.append(variable)
    if kind == "vertex":
        returned = annotations.get("return", {})
        if not isinstance(returned, dict):
            raise ShaderCompileError(f"{where}: annotate the varyings as a dict, e.g. -> {{'v_color': vec3}}")
        for name, annotation in returned.items():
            if name == "gl_Position":
                continue
            interpolation = "smooth"
            if isinstance(annotation, Qualified):
                annotation, interpolation = annotation.type, annotation.interpolation
            type_name = _type_name(annotation, f"{where}, output {name}")
            if type_name in ("int", "bool") or type_name.startswith("mat"):
                raise ShaderCompileError(f"{where}: varying {name!r} of type {type_name} is not supported "
                                         "(float and vecN varyings only)")
            interface.outputs.append(Variable(name, type_name, interpolation))
    return interface


# ---------------------------------------------------------------- source transform

class _Float32Literals(ast.NodeTransformer):
    """GLSL literals are 32-bit: 0.5 -> float32(0.5); float(x) -> float32(x)."""

    def visit_Constant(self, node):
        if type(node.value) is float:
            return ast.copy_location(ast.Call(ast.Name("_float32", ast.Load()), [node], []), node)
        return node

    def visit_Call(self, node):
        self.generic_visit(node)
        if isinstance(node.func, ast.Name) and node.func.id == "float":
            node.func = ast.copy_location(ast.Name("_float32", ast.Load()), node.func)
        return node


class _DiscardToReturn(ast.NodeTransformer):
    """Fragment shaders: `discard()` -> `return vec4(0.0), False`; `return c` -> `return c, True`."""

    def visit_FunctionDef(self, node):
        if getattr(self, "_inside", False):
            return node  # nested functions keep their own returns
        self._inside = True
        self.generic_visit(node)
        return node

    def visit_Expr(self, node):
        call = node.value
        if isinstance(call, ast.Call) and isinstance(call.func, ast.Name) and call.func.id == "discard":
            dead = ast.Tuple([ast.Call(ast.Name("_vec4", ast.Load()),
                                       [ast.Call(ast.Name("_float32", ast.Load()), [ast.Constant(0.0)], [])], []),
                              ast.Constant(False)], ast.Load())
            return ast.copy_location(ast.Return(dead), node)
        return node

    def visit_Return(self, node):
        value = node.value if node.value is not None else ast.Constant(None)
        return ast.copy_location(ast.Return(ast.Tuple([value, ast.Constant(True)], ast.Load())), node)


def _source_tree(function):
    try:
        lines, first_line = inspect.getsourcelines(function)
    except (OSError, TypeError) as error:
        raise ShaderCompileError(f"cannot read the source of {function.__qualname__}: {error} "
                                 "(shaders must be defined in a .py file)") from None
    tree = ast.parse(textwrap.dedent("".join(lines)))
    ast.increment_lineno(tree, first_line - 1)
    definition = tree.body[0]
    if not isinstance(definition, ast.FunctionDef):
        raise ShaderCompileError(f"{function.__qualname__} is not a plain function definition")
    definition.decorator_list = []
    return tree


def _module_helpers(function):
    """Plain functions of the shader's own file that it may call: they are compiled alongside it."""
    filename = function.__code__.co_filename
    return {name: value for name, value in function.__globals__.items()
            if isinstance(value, types.FunctionType) and value is not function
            and value.__code__.co_filename == filename}


def transform(function, kind, _namespace=None):
    """The shader rewritten for compilation (see module docstring), as a Numba dispatcher."""
    namespace = _namespace
    if namespace is None:
        namespace = dict(function.__globals__)
        namespace.update(_float32=np.float32, _vec4=glsl.vec4)
        for name, helper in _module_helpers(function).items():
            namespace[name] = transform(helper, "helper", namespace)
    tree = _Float32Literals().visit(_source_tree(function))
    arguments = tree.body[0].args
    arguments.args += arguments.kwonlyargs  # uniforms: positional after the inputs (Numba binds keyword-only
    arguments.kwonlyargs, arguments.kw_defaults = [], []  # parameters unreliably)
    if kind == "fragment":
        tree = _DiscardToReturn().visit(tree)
    ast.fix_missing_locations(tree)
    code = compile(tree, function.__code__.co_filename, "exec")
    local = {}
    exec(code, namespace, local)
    return numba.njit(error_model="numpy")(local[function.__name__])


def python_shader(interface):
    """The shader as plain Python (debug mode), with the calling convention of the transformed one:
    inputs then uniforms by position, and a fragment shader returning (colour, alive)."""
    function = interface.function
    n_inputs = len(interface.inputs)
    names = [v.name for v in interface.uniforms]

    def call(args):
        return function(*args[:n_inputs], **dict(zip(names, args[n_inputs:])))

    if interface.kind == "fragment":
        def fragment(*args):
            try:
                return call(args), True
            except Discard:
                return glsl.vec4(0.0), False
        return fragment
    return lambda *args: call(args)


# ---------------------------------------------------------------- programs

@dataclass
class Program:
    vertex: ShaderInterface
    fragment: ShaderInterface
    varyings: list                # the vertex outputs, in order; each component one column of the arrays
    uniforms: dict                # name -> Variable (vertex and fragment together)

    @cached_property
    def varying_offsets(self):
        offsets, offset = {}, 0
        for variable in self.varyings:
            offsets[variable.name] = offset
            offset += variable.size
        return offsets

    @cached_property
    def varying_width(self):
        return sum(v.size for v in self.varyings)

    @cached_property
    def interpolation_modes(self):
        return np.array([INTERPOLATION_MODES[v.interpolation] for v in self.varyings for _ in range(v.size)],
                        np.int8)


def link(vertex_function, fragment_function):
    vertex = describe(vertex_function, "vertex")
    fragment = describe(fragment_function, "fragment")
    outputs = {v.name: v for v in vertex.outputs}
    for variable in fragment.inputs:
        if variable.name in FRAGMENT_BUILTINS:
            continue
        if variable.name not in outputs:
            raise ShaderCompileError(
                f"link error: fragment shader {fragment.function.__qualname__} ({fragment.location}) reads "
                f"varying {variable.name!r}, which vertex shader {vertex.function.__qualname__} does not "
                f"write (it writes: {', '.join(outputs) or 'nothing'})")
        if outputs[variable.name].type != variable.type:
            raise ShaderCompileError(f"link error: varying {variable.name!r} is {outputs[variable.name].type} "
                                     f"in the vertex shader but {variable.type} in the fragment shader")
    uniforms = {}
    for variable in vertex.uniforms + fragment.uniforms:
        known = uniforms.setdefault(variable.name, variable)
        if known.type != variable.type:
            raise ShaderCompileError(f"link error: uniform {variable.name!r} is {known.type} in one shader "
                                     f"and {variable.type} in the other")
    for variable in vertex.inputs:
        if variable.name in uniforms:
            raise ShaderCompileError(f"link error: {variable.name!r} is both an attribute and a uniform")
    return Program(vertex, fragment, vertex.outputs, uniforms)


# ---------------------------------------------------------------- generated modules and the cache

CACHE_DIR = Path(os.environ.get("PIPELINE_CACHE_DIR", Path(__file__).resolve().parent.parent / ".cache"))
_registry = {}   # module key -> (vertex dispatcher, fragment dispatcher), read by the generated modules


# Modules the generated loops never call: editing them need not recompile every program.
_NOT_IN_LOOPS = {"__init__.py", "__main__.py", "context.py", "draw.py", "formats.py", "compare.py", "scene.py",
                 "fuzz.py", "reference.py", "transforms.py"}


def _pipeline_fingerprint():
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(p for p in Path(__file__).parent.glob("*.py") if p.name not in _NOT_IN_LOOPS):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


_FINGERPRINT = _pipeline_fingerprint()


def _file_digest(function):
    try:
        return hashlib.sha256(Path(function.__code__.co_filename).read_bytes()).hexdigest()
    except OSError:
        return function.__code__.co_filename


def registered_shaders(key):
    return _registry[key]


def _module_source(program, key):
    from . import fragment_stage, vertex_stage
    return "\n".join([
        '"""Generated by pipeline.shader_compiler; do not edit.',
        f"vertex shader:   {program.vertex.function.__qualname__} ({program.vertex.location})",
        f'fragment shader: {program.fragment.function.__qualname__} ({program.fragment.location})"""',
        "import numpy as np",
        "from pipeline.glsl import vec2, vec3, vec4",
        "from pipeline.glsl import " + ", ".join(sorted(
            {f"load_{t}" for t in glsl.TYPES} | {f"store_{t}" for t in glsl.TYPES if t in ("float",) or t.startswith("vec")})),
        "from numba import prange",
        "from pipeline.jit import kernel, parallel_kernel",
        "from pipeline.rasterizer import snap, signed_area, edge_setup, pixel_bounds, covered_span, "
        "covered_span_narrow, owns_rows, BAND_BITS, NARROW",
        "from pipeline.culling import is_front_facing, is_culled, draw_stage_culls",
        "from pipeline.clipping import outcode",
        "from pipeline.viewport import window_of_shaded_vertex",
        "from pipeline.interpolation import setup_deltas, plane, evaluate",
        "from pipeline.depth_test import to_z24, passes",
        "from pipeline.output_merge import pack_unorm8, merge",
        "from pipeline.shader_compiler import registered_shaders",
        f"vertex_shader, fragment_shader = registered_shaders({key!r})",
        "",
        vertex_stage.generate_loop(program),
        "",
        fragment_stage.generate_loop(program),
    ])


@dataclass
class CompiledProgram:
    program: Program
    run_vertex_shader: object
    run_fragment_stage: object
    debug: bool

    @cached_property
    def fragment_uniforms(self):
        return [v.name for v in self.program.fragment.uniforms]


def compile_program(program, debug=False):
    """The program's stage loops: compiled and cached, or (debug) plain Python running the shaders as
    written, so that a debugger can step through them."""
    key = hashlib.sha256("\n".join([
        _FINGERPRINT, _file_digest(program.vertex.function), program.vertex.function.__qualname__,
        _file_digest(program.fragment.function), program.fragment.function.__qualname__,
    ]).encode()).hexdigest()[:24]
    name = f"program_{key}"
    if debug:
        namespace = {"__name__": f"pipeline_debug_{name}"}
        _registry[key + "-debug"] = (python_shader(program.vertex), python_shader(program.fragment))
        source = _module_source(program, key + "-debug").replace("@kernel\n", "").replace("@parallel_kernel\n", "")
        exec(compile(source, f"<debug {name}>", "exec"), namespace)
        return CompiledProgram(program, namespace["run_vertex_shader"], namespace["run_fragment_stage"], True)
    if key not in _registry:
        _registry[key] = (transform(program.vertex.function, "vertex"),
                          transform(program.fragment.function, "fragment"))
    module_name = f"pipeline_kernels.{name}"
    module = sys.modules.get(module_name)
    if module is None:
        path = CACHE_DIR / "kernels" / f"{name}.py"
        if not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            temporary = path.with_suffix(f".{os.getpid()}.tmp")
            temporary.write_text(_module_source(program, key))
            os.replace(temporary, path)  # atomic: concurrent processes never see half a file
        spec = importlib.util.spec_from_file_location(module_name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        sys.modules[module_name] = module
    try:
        module.run_vertex_shader.compile(_vertex_signature(program))
        module.run_fragment_stage.compile(_fragment_signature(program))
    except numba.core.errors.NumbaError as error:
        raise ShaderCompileError(_explain(error, program)) from None
    return CompiledProgram(program, module.run_vertex_shader, module.run_fragment_stage, False)


# The stage loops' exact argument types: compiling them when the program is made reports shader errors
# where GL does (at link time), and loads a cached build when there is one (Dispatcher.compile looks
# in the on-disk cache first), so that a warm start compiles nothing.
def _array(dtype, ndim=1):
    return numba.types.Array(numba.from_dtype(np.dtype(dtype)), ndim, "C")


def _uniform_types(variables):
    return [_array(np.int32 if v.type in ("int", "bool") else np.float32) for v in variables]


def _vertex_signature(program):
    shader = program.vertex
    arguments = [numba.types.int64, numba.types.int64, numba.types.int64, _array(np.int32)]
    for v in shader.inputs:
        if v.name not in VERTEX_BUILTINS:
            arguments += [_array(np.int32 if v.type in ("int", "bool") else np.float32), numba.types.int64]
    arguments += _uniform_types(shader.uniforms) + [_array(np.float32)] * 4
    arguments += [_array(np.float32, 2), _array(np.int32)]
    return tuple(arguments)


def _fragment_signature(program):
    i64, boolean = numba.types.int64, numba.types.boolean
    return tuple([_array(np.int32, 2), _array(np.bool_), _array(np.float32, 2), _array(np.float32, 2)]
                 + _uniform_types(program.fragment.uniforms)
                 + [_array(np.uint32, 2), _array(np.uint32, 2), numba.types.uint32, i64, boolean, boolean, i64,
                    boolean, i64, i64])


_REASONS = [r"raised a specific error:\s*\n\s*(?:\w+Error: )?(.+)", r"(Untyped global name .+)",
            r"NameError: (.+)", r"(Unknown attribute .+)", r"(No implementation of function .+)",
            r"(Cannot unify .+)", r"(Invalid use of .+)"]


def _explain(error, program):
    """A Numba error, cut down to the user's file, line, source and the reason."""
    text = str(error)
    files = {program.vertex.function.__code__.co_filename, program.fragment.function.__code__.co_filename}
    location = None
    for match in re.finditer(r'File "([^"]+)", line (\d+)', text):
        path = os.path.abspath(match.group(1))
        if path in files:
            location = (path, int(match.group(2)))
            break
    reason = next((m.group(1).strip() for m in (re.search(p, text) for p in _REASONS) if m),
                  text.strip().splitlines()[-1] if text.strip() else type(error).__name__)
    reason = re.sub(r"\s+", " ", reason)
    if location is None:
        return f"{program.vertex.function.__qualname__}/{program.fragment.function.__qualname__}: {reason}"
    path, line = location
    where = "in a helper function"
    for interface in (program.vertex, program.fragment):
        lines, first = inspect.getsourcelines(interface.function)
        if interface.function.__code__.co_filename == path and first <= line < first + len(lines):
            where = f"in {interface.kind} shader {interface.function.__qualname__}"
    return f"{path}:{line}: {where}: {reason}\n    {linecache.getline(path, line).strip()}"

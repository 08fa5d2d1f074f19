"""A shader's interface, read from its signature: positional parameters are inputs (vertex attributes, or
varyings for a fragment shader, or the stage's built-ins), keyword-only parameters are uniforms, and a
vertex shader's return annotation names its varyings, e.g. `-> {"v_color": vec3, "v_id": flat(vec2)}`; it
returns (gl_Position, *varyings) in that order, or (gl_Position, gl_PointSize, *varyings) when the annotation
names `"gl_PointSize": float` first. A fragment shader returns its colour (a vec4, or a float,
vec2 or vec3, or an int or uint vector for an integer attachment, as annotated), or with several outputs names
them, `-> {"f_color": vec4, "f_normal": vec3}`, and returns them in that order: locations 0, 1, ..."""
import ast
import inspect
import textwrap
import types
from dataclasses import dataclass, field

from ..shading import types as shading_types
from ..shading.qualifiers import Qualified
from .errors import ShaderCompileError

# The built-in inputs each stage may take as parameters, with their GLSL types (GLSL 3.30 section 7.1).
BUILTIN_INPUTS = {
    "vertex": {"gl_VertexID": "int", "gl_InstanceID": "int"},
    "fragment": {"gl_FragCoord": "vec4", "gl_FrontFacing": "bool", "gl_PointCoord": "vec2"},
}

# Calls a straight-line fragment shader may make: cheap arithmetic, the same work in every SIMD lane.
_CHEAP_CALLS = {"vec2", "vec3", "vec4", "mat2", "mat3", "mat4", "float", "dot", "cross", "mix", "clamp", "min",
                "max", "abs", "floor", "ceil", "fract", "step", "sign", "mod"}


@dataclass
class Variable:
    name: str
    type: str                 # GLSL type name: "float", "vec3", "mat4", "int", "uvec2", "bool", "vec3[4]"
    interpolation: str = "smooth"
    struct: object = None     # the @struct class of a struct uniform (or of its elements, for an array)

    @property
    def size(self):
        if self.struct is not None:
            return self.struct.glsl_size * (shading_types.array_parts(self.type) or (None, 1))[1]
        return shading_types.size(self.type)

    @property
    def is_integer(self):
        """Stored as int32 (a struct is stored as float32, its ints as their bits)."""
        return self.struct is None and shading_types.is_integer(self.type)

    @property
    def leaves(self):
        """(name, type, offset) of each value OpenGL gives a location: the variable itself, or a struct's
        members (`light.pos`, `lights[1].pos`), with their offsets in its flat storage."""
        if self.struct is None:
            return [(self.name, self.type, 0)]
        parts = shading_types.array_parts(self.type)
        if parts is None:
            return shading_types.struct_leaves(self.struct, self.name)
        return [leaf for k in range(parts[1])
                for leaf in shading_types.struct_leaves(self.struct, f"{self.name}[{k}]", k * self.struct.glsl_size)]


@dataclass
class ShaderInterface:
    function: types.FunctionType
    kind: str                                           # "vertex" or "fragment"
    inputs: list = field(default_factory=list)          # Variables, in parameter order (incl. built-ins)
    uniforms: list = field(default_factory=list)        # Variables
    outputs: list = field(default_factory=list)         # vertex: the varyings after gl_Position
    colours: list = field(default_factory=list)         # fragment: its outputs (location 0, 1, ...) as Variables
    writes_point_size: bool = False                     # vertex: returns gl_PointSize after gl_Position

    @property
    def builtins(self):
        return BUILTIN_INPUTS[self.kind]

    @property
    def returns(self):
        """A fragment shader's return type: its one output's, or the tuple of its outputs' types."""
        types_ = tuple(v.type for v in self.colours)
        return types_[0] if len(types_) == 1 else types_

    @property
    def attributes(self):
        """The inputs that are not built-ins: vertex attributes, or a fragment shader's varyings."""
        return [v for v in self.inputs if v.name not in self.builtins]

    @property
    def straight_line(self):
        """No branches, loops, discard, helper calls or transcendental built-ins: cheap, uniform arithmetic
        that LLVM vectorizes when the shader runs over a whole span (see kernels.fragment_loop)."""
        for node in ast.walk(source_tree(self.function).body[0]):
            if isinstance(node, (ast.If, ast.IfExp, ast.For, ast.While, ast.BoolOp)):
                return False
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id not in _CHEAP_CALLS:
                return False
        return True

    @property
    def location(self):
        code = self.function.__code__
        return f"{code.co_filename}:{code.co_firstlineno}"


def source_tree(function):
    """The function's definition as an AST, with the line numbers of its file and no decorators."""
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


def module_helpers(function):
    """Plain functions of the shader's own file that it may call: they are compiled alongside it."""
    filename = function.__code__.co_filename
    return {name: value for name, value in function.__globals__.items()
            if isinstance(value, types.FunctionType) and value is not function
            and value.__code__.co_filename == filename}


COLOUR_TYPES = ("float", "vec2", "vec3", "vec4", "int", "ivec2", "ivec3", "ivec4", "uint", "uvec2", "uvec3", "uvec4")
DEFAULT_COLOUR = "frag_color"   # the name of a lone output annotated by its type alone


def _colours(annotation, where):
    """A fragment shader's outputs: a float or int vector each (1 to 4 components); the components one lacks
    are written as 0, as llvmpipe writes an `out vec3` (measured: (r, g, b, 0))."""
    named = annotation.items() if isinstance(annotation, dict) else [(DEFAULT_COLOUR, annotation)]
    colours = []
    for name, output in named:
        type_name = shading_types.type_name_of(output) if not isinstance(output, (dict, Qualified)) else None
        if type_name not in COLOUR_TYPES:
            what = f"output {name!r}" if isinstance(annotation, dict) else "its colour"
            raise ShaderCompileError(f"{where}: a fragment shader returns {what}: annotate it -> vec4 (or float, "
                                     f"vec2, vec3, an int or uint vector), not {output!r}")
        if not isinstance(name, str) or not name.isidentifier() or name.startswith("gl_"):
            raise ShaderCompileError(f"{where}: output name {name!r} is not a name a shader may declare")
        colours.append(Variable(name, type_name))
    if not colours:
        raise ShaderCompileError(f"{where}: a fragment shader returns at least one output")
    return colours


def _type_name(annotation, where):
    if isinstance(annotation, Qualified):
        raise ShaderCompileError(f"{where}: an interpolation qualifier belongs on the vertex shader's outputs")
    name = shading_types.type_name_of(annotation)
    if name is not None:
        return name
    raise ShaderCompileError(f"{where}: {annotation!r} is not a shader type "
                             f"(use float, int, bool, {', '.join(n for n in shading_types.TYPES if n != 'float')})")


def describe(function, kind):
    """The interface of a vertex or fragment shader function."""
    if not isinstance(function, types.FunctionType):
        raise ShaderCompileError(f"the {kind} shader must be a Python function, not {type(function).__name__}"
                                 " (GLSL source goes to a moderngl context; see pipeline.tools.scene.program_pair)")
    interface = ShaderInterface(function, kind)
    where = f"{kind} shader {function.__qualname__} ({interface.location})"
    try:
        annotations = inspect.get_annotations(function, eval_str=True)
    except Exception as error:
        raise ShaderCompileError(f"{where}: cannot evaluate its annotations: {error}") from None
    for parameter in inspect.signature(function).parameters.values():
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
            raise ShaderCompileError(f"{where}: *args and **kwargs are not allowed in a shader")
        if parameter.name in interface.builtins:
            if parameter.kind == parameter.KEYWORD_ONLY:
                raise ShaderCompileError(f"{where}: the built-in {parameter.name} is an input, not a uniform")
            interface.inputs.append(Variable(parameter.name, interface.builtins[parameter.name]))
            continue
        if parameter.name.startswith("gl_"):        # a GLSL built-in this stage does not offer, or not here
            raise ShaderCompileError(f"{where}: {parameter.name} is not a built-in input of a {kind} shader the "
                                     f"emulator has (it has {', '.join(interface.builtins)}; per-sample shading's "
                                     "gl_SampleID and gl_SamplePosition are not emulated)")
        if parameter.name not in annotations:
            raise ShaderCompileError(f"{where}: parameter {parameter.name!r} needs a type annotation")
        annotation = annotations[parameter.name]
        variable = Variable(parameter.name, _type_name(annotation, f"{where}, {parameter.name}"))
        if shading_types.component_type(variable.type) == "bool" and parameter.kind != parameter.KEYWORD_ONLY:
            raise ShaderCompileError(f"{where}: input {parameter.name!r} is a {variable.type}: GLSL has no bool "
                                     "attributes or varyings (use an int, or a uniform)")
        element = annotation.element if isinstance(annotation, shading_types.ArrayType) else annotation
        if shading_types.type_name_of(element) in shading_types.SAMPLERS:
            if parameter.kind != parameter.KEYWORD_ONLY:
                raise ShaderCompileError(f"{where}: {parameter.name!r} is a {variable.type}: samplers are uniforms "
                                         "(keyword-only parameters, after a *)")
            if element is not annotation:
                raise ShaderCompileError(f"{where}: uniform {parameter.name!r}: arrays of samplers are not "
                                         "supported (declare one uniform per texture unit)")
        if shading_types.is_struct(element):
            if parameter.kind != parameter.KEYWORD_ONLY:
                raise ShaderCompileError(f"{where}: input {parameter.name!r} is a struct: structs are uniforms "
                                         "(keyword-only parameters) or local variables")
            variable.struct = element
        if parameter.kind == parameter.KEYWORD_ONLY:
            interface.uniforms.append(variable)
        elif "[" in variable.type:
            raise ShaderCompileError(f"{where}: input {parameter.name!r} is an array: arrays are uniforms "
                                     "(keyword-only parameters) or local variables")
        else:
            interface.inputs.append(variable)
    if kind == "fragment":
        interface.colours = _colours(annotations.get("return", shading_types.vec4), where)
    if kind == "vertex":
        returned = annotations.get("return", {})
        if not isinstance(returned, dict):
            raise ShaderCompileError(f"{where}: annotate the varyings as a dict, e.g. -> {{'v_color': vec3}}")
        names = [name for name in returned if name != "gl_Position"]
        if "gl_PointSize" in names:
            if names[0] != "gl_PointSize" or shading_types.type_name_of(returned["gl_PointSize"]) != "float":
                raise ShaderCompileError(f"{where}: gl_PointSize is a float, named first after gl_Position: "
                                         "-> {'gl_PointSize': float, 'v_color': vec3} returns (position, size, colour)")
            interface.writes_point_size = True
        for name, annotation in returned.items():
            if name in ("gl_Position", "gl_PointSize"):
                continue
            interpolation = "smooth"
            if isinstance(annotation, Qualified):
                annotation, interpolation = annotation.type, annotation.interpolation
            type_name = _type_name(annotation, f"{where}, output {name}")
            component = shading_types.component_type(type_name)
            if component in ("int", "uint") and interpolation != "flat":
                raise ShaderCompileError(f"{where}: varying {name!r} is an {type_name}: declare it flat({type_name}) "
                                         "(GLSL 3.30 section 4.3.4: integer varyings are not interpolated)")
            if component not in ("float", "int", "uint") or type_name.startswith("mat") or "[" in type_name \
                    or shading_types.is_struct(annotation):
                raise ShaderCompileError(f"{where}: varying {name!r} of type {type_name} is not supported "
                                         "(float and vector varyings, and flat integer ones)")
            interface.outputs.append(Variable(name, type_name, interpolation))
    return interface

"""The shader's types, worked out from its source before Numba sees it: the type of every expression and
local variable, the helpers it calls (typed once per list of argument types, as GLSL overloads them), and
the places where GLSL converts an int to a float. Whatever is not GLSL is refused here, with the file and
line: Python constructs with no GLSL meaning, a variable that changes type, a value of the wrong type
returned, a vertex shader returning more or fewer values than it declares.

Both pipelines read the result: the compiler (transform.py) makes GLSL's implicit conversions explicit, and
the translator (glsl_writer.py) declares each variable with its type."""
import ast
import builtins
import inspect
import numbers
import types as python_types
from dataclasses import dataclass, field

import numpy as np

from ..shading import types as shading_types
from ..shading.qualifiers import Qualified, discard
from ..shading.types import MATRIX_TYPES, SCALAR_TYPES, VECTOR_TYPES, component_type, vector_size, vector_type
from .builtins import BIASED_ARGUMENTS, BY_OBJECT, FLOAT_TYPES, FRAGMENT_ONLY, OFFSET_ARGUMENT, is_reserved
from .errors import ShaderCompileError, located
from .interface import module_helpers, source_tree

_CONSTRUCTORS = {id(cls): name for name, cls in shading_types.TYPES.items() if name not in SCALAR_TYPES}
_INTEGERS = ("int", "uint")
_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//", ast.Mod: "%",
              ast.Pow: "**", ast.MatMult: "@", ast.BitAnd: "&", ast.BitOr: "|", ast.BitXor: "^",
              ast.LShift: "<<", ast.RShift: ">>"}
_COMPARISONS = {ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">=", ast.Eq: "==", ast.NotEq: "!="}

# Python constructs with no GLSL meaning, and what to write instead.
_REFUSED = {
    ast.Import: "import: a shader cannot import; the dialect's names come from `from pipeline.glsl import *` "
                "at the top of the file",
    ast.ImportFrom: "import: a shader cannot import; the dialect's names come from `from pipeline.glsl import *` "
                    "at the top of the file",
    ast.List: "a list: use a vector (vec2, vec3, vec4)",
    ast.Dict: "a dict: use separate variables",
    ast.Set: "a set: use separate variables",
    ast.ListComp: "a comprehension: use a for loop",
    ast.SetComp: "a comprehension: use a for loop",
    ast.DictComp: "a comprehension: use a for loop",
    ast.GeneratorExp: "a generator: use a for loop",
    ast.Yield: "yield: a shader returns one value",
    ast.YieldFrom: "yield: a shader returns one value",
    ast.Lambda: "lambda: define a helper function at the top level of the file",
    ast.Try: "try: GLSL has no exceptions",
    ast.Raise: "raise: GLSL has no exceptions (a fragment shader can discard(); raise runs in debug mode only)",
    ast.Assert: "assert: GLSL has no exceptions (assert runs in debug mode only)",
    ast.With: "with: GLSL has no context managers",
    ast.Global: "global: a shader cannot change module variables; pass them as uniforms",
    ast.Nonlocal: "nonlocal: a shader cannot change outer variables",
    ast.Delete: "del: GLSL variables live to the end of their function",
    ast.ClassDef: "a class inside a shader: define types at the top level of the file",
    ast.FunctionDef: "a function inside a shader: define helpers at the top level of the file",
    ast.AsyncFunctionDef: "async: GLSL has no coroutines",
    ast.Await: "await: GLSL has no coroutines",
    ast.JoinedStr: "an f-string: GLSL has no strings",
    ast.Starred: "*unpacking: pass each argument",
    ast.NamedExpr: "the := operator: assign in a statement of its own",
    ast.Slice: "a slice: use a swizzle (v.xy) or index one component",
    ast.Match: "match: use if / elif / else",
}


@dataclass
class FunctionTypes:
    """One function typed for one list of argument types."""
    function: python_types.FunctionType
    kind: str                                   # "vertex", "fragment" or "helper"
    tree: ast.FunctionDef
    parameters: list                            # [(name, type)]
    returns: object = None                      # a type name; a tuple of them (vertex); None for void
    variables: dict = field(default_factory=dict)   # local name -> type, in order of first assignment
    expressions: dict = field(default_factory=dict)  # id(ast node) -> type
    converted: dict = field(default_factory=dict)    # position of an int or uint value GLSL converts -> float type
    integer_operations: dict = field(default_factory=dict)  # position of a scalar int or uint operation that needs
    #                                                      GLSL's meaning -> "int" or "uint"
    casts: dict = field(default_factory=dict)        # position of int(x) or uint(x) -> the shading/integer function
    written: dict = field(default_factory=dict)      # position of a vector or matrix written in part -> its type
    arrays: set = field(default_factory=set)         # positions of the array constructions `array(T, N)(...)`
    calls: dict = field(default_factory=dict)        # id(ast.Call) -> FunctionTypes of the helper called
    first_assignment: dict = field(default_factory=dict)  # local name -> the statement that first assigns it
    builtins_called: set = field(default_factory=set)  # names of the built-ins it calls

    def type_of(self, node):
        return self.expressions[id(node)]


def position(node):
    """Where an expression is in its file: the key that finds it again in another parse of the source."""
    return node.lineno, node.col_offset, node.end_lineno, node.end_col_offset


@dataclass
class ShaderTypes:
    shader: FunctionTypes
    helpers: list                               # FunctionTypes of every helper instance, callees first
    structs: dict = field(default_factory=dict)  # struct name -> @struct class, in order of first use

    def _merged(self, what):
        return {k: v for function in (self.shader, *self.helpers) for k, v in getattr(function, what).items()}

    @property
    def conversions(self):
        """Position of each int or uint value converted to a float type -> that type, in the shader and its
        helpers (all in one file; converting a value that is already a float changes nothing, so one table
        serves every instance)."""
        return self._merged("converted")

    def expression_types(self, function):
        """Position of each expression of `function` (the shader or a helper) -> its type, where every typing of
        the function gives it one type; None where they differ (a helper called with an int and with a float)."""
        found = {}
        for typed in (self.shader, *self.helpers):
            if typed.function is function:
                for node in ast.walk(typed.tree):
                    if id(node) in typed.expressions:
                        key = position(node)
                        found[key] = typed.expressions[id(node)] if found.get(key, typed.expressions[id(node)]) == \
                            typed.expressions[id(node)] else None
        return found

    @property
    def builtins_called(self):
        """The names of the built-ins the shader and its helpers call."""
        return set().union(self.shader.builtins_called, *(helper.builtins_called for helper in self.helpers))

    @property
    def casts(self):
        """Position of each int(x) and uint(x) -> the shading/integer.py function that converts x."""
        return self._merged("casts")

    @property
    def written(self):
        """Position of each vector or matrix written in part (`c.x = ...`, `m[i] = ...`) -> its type."""
        return {k: v for function in (self.shader, *self.helpers) for k, v in function.written.items()}

    @property
    def arrays(self):
        """Positions of the array constructions, in the shader and its helpers."""
        return set().union(self.shader.arrays, *(helper.arrays for helper in self.helpers))

    @property
    def integer_operations(self):
        """Position of each scalar int or uint operation that needs GLSL's 32-bit meaning (+ - * // % << >>, unary
        - and ~, and their augmented assignments) -> "int" or "uint", in the shader and its helpers."""
        return self._merged("integer_operations")


def check(interface, debug=False):
    """The types of a shader (a compiler.interface.ShaderInterface) and of the helpers it calls. In debug mode
    a call made as a statement of its own that is not shader code (`seen.append(gl_FragCoord)`,
    `breakpoint()`), `assert` and `raise` are let through untyped: they run as Python and cannot change the
    picture."""
    refuse_recursion(interface)
    refuse_reserved_names(interface)
    helpers = module_helpers(interface.function)
    parameters = [(v.name, v.type) for v in interface.inputs + interface.uniforms]
    program = _Program(helpers, debug)
    shader = _Checker(program, interface.function, interface.kind, parameters, interface).run()
    types = ShaderTypes(shader, program.order, program.structs)
    for helper in types.helpers if interface.kind == "vertex" else ():
        for name in sorted(helper.builtins_called & set(FRAGMENT_ONLY)):
            raise ShaderCompileError(located(helper.function, helper.tree.lineno, "helper",
                                             f"{name}() is for fragment shaders, and vertex shader "
                                             f"{interface.function.__qualname__} calls this helper"))
    return types


def refuse_reserved_names(interface):
    """Attributes, uniforms and varyings keep their names in GLSL (moderngl finds them by name), so a name
    GLSL reserves is refused in both pipelines."""
    where = f"{interface.kind} shader {interface.function.__qualname__} ({interface.location})"
    for variable in interface.attributes + interface.uniforms + interface.outputs:
        if is_reserved(variable.name):
            raise ShaderCompileError(f"{where}: {variable.name!r} is reserved in GLSL 3.30 (a keyword, a built-in's "
                                     "name, or a name starting with gl_ or containing __): rename it")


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


class _Program:
    def __init__(self, helpers, debug):
        self.helpers, self.debug = helpers, debug
        self.structs = {}                       # struct name -> its @struct class
        self.instances = {}                     # (function, argument types) -> FunctionTypes
        self.order = []

    def instance(self, function, argument_types, caller, line):
        tree = source_tree(function).body[0]
        annotations = _annotations(function)
        parameters = [(a.arg, _annotation_type(annotations.get(a.arg)) or given)
                      for a, given in zip(tree.args.args, argument_types)]
        key = (function, tuple(parameters))
        if key not in self.instances:
            names = [a.arg for a in tree.args.args]
            if tree.args.kwonlyargs or tree.args.vararg or tree.args.kwarg or tree.args.defaults:
                raise caller.error(line, f"helper {function.__name__}: parameters with defaults, keyword-only "
                                         "parameters, *args and **kwargs have no GLSL meaning")
            if len(names) != len(argument_types):
                raise caller.error(line, f"{function.__name__} takes {len(names)} arguments, given "
                                         f"{len(argument_types)}")
            for (name, declared), given in zip(parameters, argument_types):
                if not convertible(given, declared):
                    raise caller.error(line, f"{function.__name__}'s parameter {name} is {declared}, given {given}")
            self.instances[key] = _Checker(self, function, "helper", parameters).run()
            self.order.append(self.instances[key])
        return self.instances[key]


def _annotations(function):
    try:
        return inspect.get_annotations(function, eval_str=True)
    except Exception:
        return {}


def convertible(given, wanted, literal=False):
    """Whether GLSL takes a value of type `given` where a `wanted` goes: the same type, an int or uint scalar or
    vector where the float type of its size goes (GLSL 3.30 section 4.1.10), or (`literal`) a non-negative int
    literal where a uint goes."""
    if given == wanted or (literal and given == "int" and wanted == "uint"):
        return True
    return component_type(given) in _INTEGERS and given not in MATRIX_TYPES and \
        vector_type("float", vector_size(given)) == wanted


def _is_literal(node):
    """A non-negative int literal: it may stand for a uint (GLSL spells it 7u)."""
    value = _constant_int(node)
    return value is not None and value >= 0


def _annotation_type(annotation):
    return shading_types.type_name_of(annotation)


def _value_type(value):
    """The shader type of a module constant, or None if it is not one."""
    if isinstance(value, (bool, np.bool_)):
        return "bool"
    if isinstance(value, numbers.Integral):
        return "int"
    if isinstance(value, numbers.Real):
        return "float"
    if isinstance(value, shading_types._Value):
        return value.glsl_name
    if type(value) is tuple and value:                 # a module array: array(float, 3)(...), or a plain tuple
        elements = {_value_type(v) for v in value}
        element = elements.pop() if len(elements) == 1 else None
        return f"{element}[{len(value)}]" if element is not None and "[" not in element else None
    return None


class _Checker:
    def __init__(self, program, function, kind, parameters, interface=None):
        self.program, self.function, self.kind, self.interface = program, function, kind, interface
        self.tree = source_tree(function).body[0]
        self.types = FunctionTypes(function, kind, self.tree, parameters)
        self.scope = dict(parameters)
        self.returned = []                      # (type, line) of every return
        self.outer = self._outer_values()
        for annotation in _annotations(function).values():
            self.register_annotation(annotation, self.tree.lineno)

    def _outer_values(self):
        values = dict(self.function.__globals__)
        code = self.function.__code__
        for name, cell in zip(code.co_freevars, self.function.__closure__ or ()):
            values[name] = cell.cell_contents
        return values

    def convert(self, node, to="float"):
        self.types.converted[position(node)] = to

    def coerce(self, node, given, wanted):
        """Whether the value `node` of type `given` may go where a `wanted` goes (convertible()); a conversion
        is recorded, and a literal standing for a uint is typed uint."""
        if given == wanted:
            return True
        if not convertible(given, wanted, _is_literal(node)):
            return False
        if wanted == "uint":
            self.types.expressions[id(node)] = "uint"
        else:
            self.convert(node, wanted)
        return True

    def error(self, line, reason):
        return ShaderCompileError(located(self.function, line, self.kind, reason))

    def run(self):
        self.refuse_loop_variable_misuse()
        self.statements(self.tree.body)
        if self.kind == "helper":
            kinds = {t for t, _ in self.returned}
            if len(kinds) > 1:
                (first, _), (other, line) = self.returned[0], next(r for r in self.returned if r[0] != self.returned[0][0])
                raise self.error(line, f"returns {other} here but {first} elsewhere")
            result = kinds.pop() if kinds else None
            declared = _annotations(self.function).get("return")
            if declared is not None and _annotation_type(declared) not in (None, result):
                raise self.error(self.tree.lineno, f"declared to return {_annotation_type(declared)} but returns "
                                                   f"{result or 'nothing'}")
            if result is not None and not _always_returns(self.tree.body):
                raise self.error(self.tree.body[-1].end_lineno, "returns a value on some paths but not at the end")
            self.types.returns = result
        else:
            if not _always_returns(self.tree.body):
                what = f"{', '.join(_vertex_results(self.interface))}" if self.kind == "vertex" else \
                    f"{_outputs_described(self.interface)} (or discard())"
                raise self.error(self.tree.body[-1].end_lineno, f"must return {what} at the end")
            self.types.returns = tuple(_vertex_results(self.interface).values()) if self.kind == "vertex" \
                else self.interface.returns
        return self.types

    def refuse_loop_variable_misuse(self):
        """A `for` variable lives in its loop: Python leaves it at the last value after the loop, GLSL one step
        further, and Python's range() ignores a write to it that GLSL's counter would see."""
        loops = [node for node in ast.walk(self.tree) if isinstance(node, ast.For) and isinstance(node.target, ast.Name)]
        counters = {loop.target.id for loop in loops}
        inside = {id(node) for loop in loops for statement in loop.body for node in ast.walk(statement)
                  if isinstance(node, ast.Name) and node.id == loop.target.id}
        targets = {id(loop.target) for loop in loops}
        for node in ast.walk(self.tree):
            if isinstance(node, ast.Name) and node.id in counters and id(node) not in targets:
                if id(node) not in inside:
                    raise self.error(node.lineno, f"{node.id} is a loop variable, used here outside its loop (Python "
                                                  "and GLSL leave it at different values): use another variable")
                if not isinstance(node.ctx, ast.Load):
                    raise self.error(node.lineno, f"assigning to the loop variable {node.id}: use another variable")

    # --- statements ---

    def statements(self, body):
        for statement in body:
            self.statement(statement)

    def statement(self, node):
        if isinstance(node, (ast.Raise, ast.Assert)) and self.program.debug:
            return                              # a debugging aid: runs as Python, cannot change the picture
        refused = _REFUSED.get(type(node))
        if refused:
            raise self.error(node.lineno, refused)
        method = getattr(self, f"statement_{type(node).__name__}", None)
        if method is None:
            raise self.error(node.lineno, f"{type(node).__name__} statements have no GLSL meaning")
        method(node)

    def statement_Pass(self, node):
        pass

    def statement_Break(self, node):
        pass

    statement_Continue = statement_Break

    def statement_Expr(self, node):
        value = node.value
        if isinstance(value, ast.Constant) and isinstance(value.value, str):
            return                              # a docstring
        if isinstance(value, ast.Call) and isinstance(value.func, ast.Name):
            target = self.lookup(value.func.id, value.func)
            if target is discard:
                if self.kind != "fragment":
                    where = "a helper" if self.kind == "helper" else "a vertex shader"
                    raise self.error(node.lineno, f"discard() in {where}: only the fragment shader itself can "
                                                  "discard (return a flag from the helper)")
                if value.args or value.keywords:
                    raise self.error(node.lineno, "discard() takes no arguments")
                return
            if target is builtins.print:
                for argument in value.args:
                    if not (isinstance(argument, ast.Constant) and isinstance(argument.value, str)):
                        self.expression(argument)
                return
        try:
            self.expression(value, void_allowed=True)
        except ShaderCompileError as error:
            if not isinstance(value, ast.Call):
                raise
            if not self.program.debug:
                raise ShaderCompileError(f"{error} (a call that is not shader code runs only in debug mode, "
                                         "create_context(debug=True))") from None

    def statement_Assign(self, node):
        if len(node.targets) != 1:
            raise self.error(node.lineno, "chained assignment (a = b = ...): assign each variable on its own")
        target = node.targets[0]
        if isinstance(target, ast.Tuple) and isinstance(node.value, ast.Call) and \
                getattr(BY_OBJECT.get(id(self.outer.get(getattr(node.value.func, "id", None)))), "name", "") == "modf":
            return self.two_results(target, node)
        if isinstance(target, ast.Tuple):
            if not isinstance(node.value, ast.Tuple) or len(node.value.elts) != len(target.elts):
                raise self.error(node.lineno, "unpacking: assign each variable on its own")
            for name, value in zip(target.elts, node.value.elts):
                self.assign(name, self.expression(value), node, value)
            return
        self.assign(target, self.expression(node.value), node, node.value)

    def two_results(self, target, node):
        """`fraction, whole = modf(x)`: GLSL's modf(x, out whole), whose two results go to two variables."""
        names = [t.id for t in target.elts if isinstance(t, ast.Name)]
        if len(target.elts) != 2 or len(names) != 2 or names[0] == names[1]:
            raise self.error(node.lineno, "modf gives two values: assign them to two variables, "
                                          "fraction, whole = modf(x)")
        self.two_results_call = node.value
        result = self.expression(node.value)
        for name in target.elts:
            self.assign(name, result, node, node.value)

    def statement_AnnAssign(self, node):
        if not isinstance(node.target, ast.Name):
            raise self.error(node.lineno, "an annotation can only declare a variable")
        try:
            annotation = eval(compile(ast.Expression(node.annotation), "<annotation>", "eval"), self.outer)
        except Exception as error:
            raise self.error(node.lineno, f"cannot evaluate the annotation: {error}") from None
        declared = _annotation_type(annotation)
        if declared is None:
            raise self.error(node.lineno, f"{ast.unparse(node.annotation)} is not a shader type")
        self.register_annotation(annotation, node.lineno)
        if node.target.id in self.scope and self.scope[node.target.id] != declared:
            raise self.error(node.lineno, f"{node.target.id} is {self.scope[node.target.id]}, declared {declared}")
        self.scope[node.target.id] = declared
        self._first_assignment(node.target.id, declared, node)
        if node.value is not None:
            self.assign(node.target, self.expression(node.value), node, node.value)

    def statement_AugAssign(self, node):
        target = node.target
        current = self.name_type(target) if isinstance(target, ast.Name) else self.part(target, node)
        result = self.binary(node.op, current, self.expression(node.value), node, target, node.value)
        if result != current:
            raise self.error(node.lineno, f"{ast.unparse(target)} is {current}; "
                                          f"{ast.unparse(target)} {_OPERATORS[type(node.op)]}= {result} would change its type")

    def part(self, target, statement):
        """The type of a written component, swizzle, element or column (`c.x`, `c.xy`, `c[i]`, `m[1][2]`) of a
        local variable or parameter; the types of the vectors and matrices written into are recorded."""
        if isinstance(target, ast.Name):
            if target.id not in self.scope:
                raise self.error(statement.lineno, f"{target.id} is not a variable of the shader: it cannot be written")
            result = self.scope[target.id]
        elif isinstance(target, ast.Attribute) and self.struct_members(self.part(target.value, statement)) is not None:
            base = self.part(target.value, statement)
            members = self.struct_members(base)
            if target.attr not in members:
                raise self.error(statement.lineno, f"struct {base} has no member {target.attr!r}")
            result = members[target.attr]
        elif isinstance(target, ast.Attribute):
            base = self.part(target.value, statement)
            indices = shading_types._swizzle(target.attr, vector_size(base)) if base in VECTOR_TYPES else None
            if indices is None:
                raise self.error(statement.lineno, f"{base} has no component or swizzle {target.attr!r}")
            if len(set(indices)) != len(indices):
                raise self.error(statement.lineno, f"the swizzle {target.attr!r} names a component twice: it cannot "
                                                   "be written")
            result = vector_type(component_type(base), len(indices))
        elif isinstance(target, ast.Subscript):
            base = self.part(target.value, statement)
            self.index(target.slice, statement.lineno)
            parts = shading_types.array_parts(base)
            if parts is None and base not in (*VECTOR_TYPES, *MATRIX_TYPES):
                raise self.error(statement.lineno, f"{base} cannot be indexed")
            result = parts[0] if parts else f"vec{base[-1]}" if base in MATRIX_TYPES else component_type(base)
        else:
            raise self.error(statement.lineno, f"{ast.unparse(target)} cannot be assigned to")
        if not isinstance(target, ast.Name):
            key = position(target.value)
            if self.types.written.setdefault(key, base) != base:
                raise self.error(statement.lineno, f"{ast.unparse(target.value)} is {base} here and "
                                                   f"{self.types.written[key]} in another call: annotate the parameter")
        self.types.expressions[id(target)] = result
        return result

    def assign(self, target, value_type, statement, value):
        if not isinstance(target, ast.Name):
            wanted = self.part(target, statement)
            if not self.coerce(value, value_type, wanted):
                raise self.error(statement.lineno, f"{ast.unparse(target)} is {wanted}; it cannot be given {value_type}")
            return
        if value_type is None:
            raise self.error(statement.lineno, f"{ast.unparse(value)} returns nothing")
        if value_type in shading_types.SAMPLERS:
            raise self.error(statement.lineno, f"{ast.unparse(value)} is a {value_type}: a sampler is a uniform, "
                                               "passed to the texture functions and helpers, never assigned (GLSL 4.1.7)")
        name = target.id
        known = self.scope.get(name)
        if known is None:
            self.scope[name] = value_type
            self._first_assignment(name, value_type, statement)
        elif known != value_type:
            if not self.coerce(value, value_type, known):
                what = "parameter" if name in dict(self.types.parameters) else "variable"
                raise self.error(statement.lineno, f"{what} {name} is {known}; assigning {value_type} would change "
                                                   "its type (use a new variable)")
        self.types.expressions[id(target)] = self.scope[name]

    def _first_assignment(self, name, type_name, statement):
        if name not in self.types.variables and name not in dict(self.types.parameters):
            self.types.variables[name] = type_name
            self.types.first_assignment[name] = statement

    def statement_If(self, node):
        self.condition(node.test)
        self.statements(node.body)
        self.statements(node.orelse)

    def statement_While(self, node):
        if node.orelse:
            raise self.error(node.lineno, "while ... else: GLSL has no loop else")
        self.condition(node.test)
        self.statements(node.body)

    def statement_For(self, node):
        if node.orelse:
            raise self.error(node.lineno, "for ... else: GLSL has no loop else")
        iterator = node.iter
        if not (isinstance(iterator, ast.Call) and isinstance(iterator.func, ast.Name)
                and self.lookup(iterator.func.id, iterator.func) is range and 1 <= len(iterator.args) <= 3
                and not iterator.keywords):
            raise self.error(node.lineno, "a shader loops over integers only: for i in range(start, stop, step)")
        for argument in iterator.args:
            if self.expression(argument) != "int":
                raise self.error(node.lineno, f"range() takes ints, given {self.type_of(argument)}")
        if len(iterator.args) == 3 and _constant_int(iterator.args[2]) in (None, 0):
            raise self.error(node.lineno, "range()'s step must be a constant int other than 0 (GLSL's loop "
                                          "condition depends on its sign)")
        if not isinstance(node.target, ast.Name):
            raise self.error(node.lineno, "the loop variable must be a name")
        self.assign(node.target, "int", node, node.target)
        self.statements(node.body)

    def statement_Return(self, node):
        if self.kind == "helper":
            self.returned.append((None if node.value is None else self.expression(node.value), node.lineno))
            return
        colours = self.interface.colours
        if self.kind == "fragment" and len(colours) == 1:
            got = self.expression(node.value) if node.value is not None else "nothing"
            wanted = colours[0].type
            if not self.coerce(node.value, got, wanted):
                raise self.error(node.lineno, f"returns {got}: a fragment shader returns the colour, a {wanted} "
                                              "as annotated")
            return
        values = node.value.elts if isinstance(node.value, ast.Tuple) else [node.value] if node.value else []
        if self.kind == "fragment":
            names, expected = [v.name for v in colours], [v.type for v in colours]
        else:
            results = _vertex_results(self.interface)
            names, expected = list(results), list(results.values())
        if len(values) != len(names):
            raise self.error(node.lineno, f"returns {len(values)} value{'s' * (len(values) != 1)}, but its annotation "
                                          f"makes it return {len(names)}: {', '.join(names)}")
        for value, name, wanted in zip(values, names, expected):
            got = self.expression(value)
            if not self.coerce(value, got, wanted):
                raise self.error(node.lineno, f"returns {got} for {name}, which is {wanted}")
        if isinstance(node.value, ast.Tuple):
            self.types.expressions[id(node.value)] = tuple(expected)

    def condition(self, test):
        got = self.expression(test)
        if got != "bool":
            raise self.error(test.lineno, f"the condition {ast.unparse(test)} is {got}; GLSL needs a bool "
                                          f"(e.g. {ast.unparse(test)} != 0{'.0' if got == 'float' else ''})")

    # --- names ---

    def lookup(self, name, node):
        """A module-level or closure value the shader reads, or a Python built-in."""
        if name in self.outer:
            return self.outer[name]
        if hasattr(builtins, name):
            return getattr(builtins, name)
        raise self.error(node.lineno, f"name {name!r} is not defined")

    def name_type(self, node):
        if node.id in self.scope:
            return self.scope[node.id]
        value = self.lookup(node.id, node)
        type_name = _value_type(value)
        if type_name is None:
            if callable(value):
                raise self.error(node.lineno, f"{node.id} is a function: call it")
            raise self.error(node.lineno, f"{node.id} is a {type(value).__name__}: a shader reads only numbers, "
                                          "vectors and matrices defined in its file (pass the rest as uniforms)")
        return type_name

    # --- expressions ---

    def type_of(self, node):
        return self.types.expressions[id(node)]

    def expression(self, node, void_allowed=False):
        refused = _REFUSED.get(type(node))
        if refused:
            raise self.error(node.lineno, refused)
        method = getattr(self, f"expression_{type(node).__name__}", None)
        if method is None:
            raise self.error(node.lineno, f"{ast.unparse(node)}: {type(node).__name__} has no GLSL meaning")
        result = method(node)
        if result is None and not void_allowed:
            raise self.error(node.lineno, f"{ast.unparse(node)} returns nothing")
        self.types.expressions[id(node)] = result
        return result

    def expression_Constant(self, node):
        value = node.value
        if isinstance(value, bool):
            return "bool"
        if isinstance(value, int):
            if 2 ** 31 <= value < 2 ** 32:
                return "uint"                   # too large for an int: a uint literal (GLSL 4000000000u)
            if not -2 ** 31 <= value < 2 ** 31:
                raise self.error(node.lineno, f"{value} fits neither a 32-bit int nor a uint")
            return "int"
        if isinstance(value, float):
            return "float"
        raise self.error(node.lineno, f"{value!r}: GLSL has no {type(value).__name__} values")

    def expression_Name(self, node):
        return self.name_type(node)

    def expression_Attribute(self, node):
        if isinstance(node.value, ast.Name) and node.value.id not in self.scope:
            owner = self.lookup(node.value.id, node.value)
            if isinstance(owner, python_types.ModuleType):
                value = getattr(owner, node.attr, None)
                if _value_type(value) in ("float", "int") and not callable(value):
                    return _value_type(value)
                raise self.error(node.lineno, f"{ast.unparse(node)}: a shader calls the dialect's built-ins, "
                                              f"not {owner.__name__}'s functions")
        owner_type = self.expression(node.value)
        members = self.struct_members(owner_type)
        if members is not None:
            if node.attr not in members:
                raise self.error(node.lineno, f"struct {owner_type} has no member {node.attr!r} "
                                              f"(it has {', '.join(members)})")
            return members[node.attr]
        if owner_type in VECTOR_TYPES:
            indices = shading_types._swizzle(node.attr, vector_size(owner_type))
            if indices is None:
                raise self.error(node.lineno, f"{owner_type} has no component or swizzle {node.attr!r}")
            return vector_type(component_type(owner_type), len(indices))
        raise self.error(node.lineno, f"{owner_type} has no attribute {node.attr!r}")

    def index(self, node, line):
        got = self.expression(node)
        if got not in _INTEGERS:
            raise self.error(line, f"an index is an int, not {got}")

    def expression_Subscript(self, node):
        owner = self.expression(node.value)
        self.index(node.slice, node.lineno)
        parts = shading_types.array_parts(owner)
        if parts is not None:
            constant = _constant_int(node.slice)
            if constant is not None and not 0 <= constant < parts[1]:
                raise self.error(node.lineno, f"index {constant} is outside {owner} (0 to {parts[1] - 1})")
            return parts[0]
        if owner in VECTOR_TYPES:
            return component_type(owner)
        if owner in MATRIX_TYPES:
            return f"vec{owner[-1]}"
        raise self.error(node.lineno, f"{owner} cannot be indexed")

    def expression_UnaryOp(self, node):
        operand = self.expression(node.operand)
        if isinstance(node.op, ast.Not):
            if operand != "bool":
                raise self.error(node.lineno, f"not {operand}: `not` takes a bool")
            return "bool"
        if isinstance(node.op, ast.Invert):
            if component_type(operand) not in _INTEGERS:
                raise self.error(node.lineno, f"~{operand}: ~ is for integers")
            if operand == "uint":
                self.types.integer_operations[position(node)] = "uint"     # ~ of the 32 bits
            return operand
        if operand in _INTEGERS and isinstance(node.op, ast.USub) and not isinstance(node.operand, ast.Constant):
            self.types.integer_operations[position(node)] = operand        # -INT_MIN wraps, -1u is 0xffffffff
        if component_type(operand) in ("float", *_INTEGERS):
            return operand
        raise self.error(node.lineno, f"-{operand}: not defined")

    def expression_BinOp(self, node):
        return self.binary(node.op, self.expression(node.left), self.expression(node.right), node, node.left,
                           node.right)

    def binary(self, op, left, right, node, left_node, right_node):
        symbol = _OPERATORS[type(op)]
        if isinstance(op, ast.Pow):
            raise self.error(node.lineno, "** : use pow(x, y)")
        if isinstance(op, ast.MatMult):
            raise self.error(node.lineno, "@ : matrices multiply with *, as in GLSL")
        # an int literal next to a uint is a uint (GLSL: 7u)
        if component_type(left) == "uint" and right == "int" and self.coerce(right_node, right, "uint"):
            right = "uint"
        if component_type(right) == "uint" and left == "int" and self.coerce(left_node, left, "uint"):
            left = "uint"
        what = f"{left} {symbol} {right}"
        arithmetic = isinstance(op, (ast.Add, ast.Sub, ast.Mult, ast.Div))
        integers = all(component_type(t) in _INTEGERS and t not in MATRIX_TYPES for t in (left, right))
        if integers:
            if isinstance(op, ast.Div):
                raise self.error(node.lineno, f"{what}: Python and GLSL disagree on it; write a // b for "
                                              "GLSL's integer division, or float(a) / b")
            result = self.integer_result(op, left, right, node)
            if result in _INTEGERS and not isinstance(op, (ast.BitAnd, ast.BitOr, ast.BitXor)):
                self.types.integer_operations[position(node)] = result    # 32-bit wrap, //, %, shifts
            return result
        if not arithmetic:
            instead = {ast.FloorDiv: "floor(a / b)", ast.Mod: "mod(a, b)"}.get(type(op))
            raise self.error(node.lineno, f"{what}: {symbol} is for integers" +
                             (f"; for floats use {instead}" if instead else ""))
        # an int or uint next to a float, vector or matrix is converted to float (GLSL 3.30 section 4.1.10)
        for side, node_ in ((0, left_node), (1, right_node)):
            operand, other = (left, right) if side == 0 else (right, left)
            if component_type(operand) in _INTEGERS and component_type(other) == "float":
                converted = vector_type("float", vector_size(operand))
                self.convert(node_, converted)
                left, right = (converted, right) if side == 0 else (left, converted)
        if left == right and left in (*FLOAT_TYPES, *MATRIX_TYPES):
            return left
        if left == "float" and right in (*FLOAT_TYPES, *MATRIX_TYPES):
            return right
        if right == "float" and left in (*FLOAT_TYPES, *MATRIX_TYPES):
            return left
        if isinstance(op, ast.Mult) and left in MATRIX_TYPES and right in FLOAT_TYPES and left[-1] == right[-1]:
            return right
        if isinstance(op, ast.Mult) and left in FLOAT_TYPES and right in MATRIX_TYPES and left[-1] == right[-1]:
            return left
        same_kind = left in FLOAT_TYPES and right in FLOAT_TYPES or left in MATRIX_TYPES and right in MATRIX_TYPES
        raise self.error(node.lineno, f"{left} {symbol} {right}: {'sizes differ' if same_kind else 'not defined'}")

    def integer_result(self, op, left, right, node):
        """The type of an operation on two integer operands (GLSL 3.30 section 5.9)."""
        what = f"{left} {_OPERATORS[type(op)]} {right}"
        left_size, right_size = vector_size(left), vector_size(right)
        if isinstance(op, (ast.LShift, ast.RShift)):      # either signedness on either side; the left's type
            if left_size == 1 and right_size > 1 or 1 < left_size != right_size > 1:
                raise self.error(node.lineno, f"{what}: shift a vector by a scalar or by a vector of its size, a "
                                              "scalar by a scalar")
            return left
        if component_type(left) != component_type(right):
            raise self.error(node.lineno, f"{what}: int and uint do not mix in GLSL 3.30; convert one with "
                                          "uint(x) or int(x)")
        if left_size == right_size or right_size == 1:
            return left
        if left_size == 1:
            return right
        raise self.error(node.lineno, f"{what}: sizes differ")

    def expression_Compare(self, node):
        if len(node.ops) != 1:
            raise self.error(node.lineno, "a chained comparison: write a < b and b < c")
        op = type(node.ops[0])
        if op not in _COMPARISONS:
            raise self.error(node.lineno, f"{ast.unparse(node)}: `is` and `in` have no GLSL meaning")
        left_node, right_node = node.left, node.comparators[0]
        left, right = self.expression(left_node), self.expression(right_node)
        if left in ("float", *_INTEGERS) and right in ("float", *_INTEGERS):
            if self.coerce(right_node, right, left) or self.coerce(left_node, left, right):
                return "bool"
            raise self.error(node.lineno, f"{left} {_COMPARISONS[op]} {right}: int and uint do not mix in GLSL "
                                          "3.30; convert one with uint(x) or int(x)")
        if left == right == "bool" and op in (ast.Eq, ast.NotEq):
            return "bool"
        raise self.error(node.lineno, f"{left} {_COMPARISONS[op]} {right}: compare scalars (vectors: not supported yet)")

    def expression_BoolOp(self, node):
        for value in node.values:
            got = self.expression(value)
            if got != "bool":
                raise self.error(node.lineno, f"{ast.unparse(value)} is {got}; `and` and `or` take bools")
        return "bool"

    def expression_IfExp(self, node):
        self.condition(node.test)
        body, orelse = self.expression(node.body), self.expression(node.orelse)
        if self.coerce(node.orelse, orelse, body):
            return body
        if self.coerce(node.body, body, orelse):
            return orelse
        raise self.error(node.lineno, f"the two values of a conditional expression are {body} and {orelse}: "
                                      "they must have the same type")

    def expression_Tuple(self, node):
        raise self.error(node.lineno, "a tuple: only a vertex shader, or a fragment shader with several outputs, "
                                      "returns several values")

    def expression_Call(self, node):
        if node.keywords:
            raise self.error(node.lineno, "keyword arguments: GLSL passes arguments by position")
        array_type = self.array_type(node.func)
        if array_type is not None:
            return self.construct_array(array_type, node)
        if not isinstance(node.func, ast.Name):
            if isinstance(node.func, ast.Attribute) and isinstance(node.func.value, ast.Name):
                owner = self.outer.get(node.func.value.id)
                if isinstance(owner, python_types.ModuleType):
                    raise self.error(node.lineno, f"{ast.unparse(node.func)}: a shader calls the dialect's built-ins "
                                                  f"(from pipeline.glsl), not {owner.__name__}'s functions")
            raise self.error(node.lineno, f"{ast.unparse(node.func)}(...): call a built-in or a helper by its name")
        name = node.func.id
        if name in self.scope:
            raise self.error(node.lineno, f"{name} is a {self.scope[name]}, not a function")
        target = self.lookup(name, node.func)
        arguments = [self.expression(a) for a in node.args]
        builtin = BY_OBJECT.get(id(target))
        if builtin is not None:
            return self.call_builtin(builtin, node, arguments)
        if id(target) in _CONSTRUCTORS:
            return self.construct(_CONSTRUCTORS[id(target)], node, arguments)
        if isinstance(target, type) and target in shading_types.SCALAR_NAMES:
            result = shading_types.SCALAR_NAMES[target]
            if len(arguments) != 1 or arguments[0] not in SCALAR_TYPES:
                raise self.error(node.lineno, f"{name}({', '.join(arguments)}): converts one scalar")
            cast = _CASTS.get((result, arguments[0]))
            if cast is not None:
                self.types.casts[position(node)] = cast
            return result
        if shading_types.is_struct(target):
            return self.construct_struct(target, node, arguments)
        if target is len:
            if len(arguments) != 1 or shading_types.array_parts(arguments[0]) is None:
                raise self.error(node.lineno, f"len({', '.join(arguments)}): len() takes an array")
            return "int"
        if target is discard or target is print:
            raise self.error(node.lineno, f"{name}() is a statement of its own")
        if isinstance(target, Qualified) or getattr(target, "__module__", "") == "pipeline.shading.qualifiers":
            raise self.error(node.lineno, f"{name}() qualifies a varying in the vertex shader's return annotation")
        if (isinstance(target, python_types.FunctionType)
                and target.__code__.co_filename == self.function.__code__.co_filename):
            instance = self.program.instance(target, arguments, self, node.lineno)
            self.types.calls[id(node)] = instance
            for argument, given, (_, declared) in zip(node.args, arguments, instance.parameters):
                self.coerce(argument, given, declared)
            return instance.returns
        if isinstance(target, python_types.FunctionType):
            raise self.error(node.lineno, f"{name} is defined in another file ({target.__code__.co_filename}): "
                                          "a shader calls helpers of its own file")
        raise self.error(node.lineno, f"{name}() is not a shader function (GLSL has no {name})")

    def register_struct(self, cls, line):
        for nested in cls.glsl_nested:                      # declared first in GLSL
            self.register_struct(nested, line)
        known = self.program.structs.setdefault(cls.glsl_name, cls)
        if known is not cls:
            raise self.error(line, f"two different structs are named {cls.glsl_name}")
        return cls.glsl_name

    def register_annotation(self, annotation, line):
        element = annotation.element if isinstance(annotation, shading_types.ArrayType) else annotation
        if shading_types.is_struct(element):
            self.register_struct(element, line)

    def struct_members(self, type_name):
        """{member: type} of a struct type the program uses, else None."""
        cls = self.program.structs.get((shading_types.array_parts(type_name) or (type_name,))[0]) \
            if type_name and "[" not in type_name else None
        return dict(cls.glsl_members) if cls is not None else None

    def construct_struct(self, cls, node, arguments):
        members = cls.glsl_members
        if len(arguments) != len(members):
            raise self.error(node.lineno, f"{cls.glsl_name}(...) takes {len(members)} values "
                                          f"({', '.join(name for name, _ in members)}), given {len(arguments)}")
        for argument, given, (name, wanted) in zip(node.args, arguments, members):
            if not self.coerce(argument, given, wanted):
                raise self.error(node.lineno, f"{cls.glsl_name}(...): {name} is {wanted}, given {given}")
        return self.register_struct(cls, node.lineno)

    def array_type(self, node):
        """The array type `array(T, N)` a call's callee spells, or None if it is not one."""
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id not in self.scope
                and self.outer.get(node.func.id) is shading_types.array):
            return None
        try:
            return eval(compile(ast.Expression(node), "<array type>", "eval"), self.outer)
        except Exception as error:
            raise self.error(node.lineno, f"{ast.unparse(node)}: {error}") from None

    def construct_array(self, array_type, node):
        element, length = shading_types.array_parts(array_type.glsl_name)
        if len(node.args) != length:
            raise self.error(node.lineno, f"{array_type!r}(...) takes {length} values, given {len(node.args)}")
        for argument in node.args:
            got = self.expression(argument)
            if not self.coerce(argument, got, element):
                raise self.error(node.lineno, f"{array_type!r}(...): a value is {got}, not {element}")
        self.types.arrays.add(position(node))
        self.register_annotation(array_type, node.lineno)
        return array_type.glsl_name

    two_results_call = None

    def call_builtin(self, builtin, node, arguments):
        if builtin.name == "modf" and node is not self.two_results_call:
            raise self.error(node.lineno, "modf gives two values: write fraction, whole = modf(x)")
        found = builtin.result(arguments, {i for i, a in enumerate(node.args) if _is_literal(a)})
        if found is None:
            raise self.error(node.lineno, f"{builtin.name}({', '.join(arguments)}): no such built-in; it takes "
                                          f"{builtin.describe_signatures()}")
        result, converted = found
        if BIASED_ARGUMENTS.get(builtin.name) == len(arguments) and self.kind == "vertex":
            raise self.error(node.lineno, f"{builtin.name}() with a bias is for fragment shaders (GLSL 8.7: a vertex "
                                          "shader's lookups have no implicit level of detail to bias)")
        if builtin.name in OFFSET_ARGUMENT and not self.constant_offset(node.args[OFFSET_ARGUMENT[builtin.name]]):
            raise self.error(node.lineno, f"{builtin.name}(): the offset must be a constant expression (GLSL 3.30 "
                                          "section 8.7), such as ivec2(1, -2) or a module constant")
        if builtin.name in FRAGMENT_ONLY and self.kind == "vertex":
            raise self.error(node.lineno, f"{builtin.name}() is for fragment shaders (GLSL 8.8: derivatives come "
                                          "from the fragment stage's quads)")
        self.types.builtins_called.add(builtin.name)
        for i, to in converted.items():
            self.coerce(node.args[i], arguments[i], to)
        return result

    def constant_offset(self, node):
        """An int vector of int literals, or a module constant's name."""
        if isinstance(node, ast.Name):
            return node.id not in self.scope and _value_type(self.function.__globals__.get(node.id)) in (
                "ivec2", "ivec3")
        return isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and \
            node.func.id in ("ivec2", "ivec3") and all(_constant_int(a) is not None for a in node.args)

    def construct(self, type_name, node, arguments):
        kinds = []
        for argument in arguments:
            if argument in SCALAR_TYPES:
                kinds.append(("s", 1))
            elif argument in VECTOR_TYPES:
                kinds.append(("v", vector_size(argument)))
            elif argument in MATRIX_TYPES:
                kinds.append(("m", int(argument[-1]) ** 2))
            else:
                raise self.error(node.lineno, f"{type_name}({', '.join(arguments)}): a {argument} cannot build a "
                                              f"{type_name}")
        if any(a in MATRIX_TYPES for a in arguments) and type_name not in (*FLOAT_TYPES, *MATRIX_TYPES):
            raise self.error(node.lineno, f"{type_name}({', '.join(arguments)}): an integer or bool vector is built "
                                          "from scalars and vectors")
        is_matrix = type_name in MATRIX_TYPES
        try:
            shading_types._ctor_plan(type_name, int(type_name[-1]), is_matrix, kinds)
        except TypeError as error:
            raise self.error(node.lineno, str(error)) from None
        return type_name


# int(x) and uint(x) as GLSL converts (result, argument type) -> the shading/integer.py function; int(int), int(bool)
# and the float() and bool() conversions need none. uint(uint) too names one, so that no call of `uint` is left.
_CASTS = {("int", "float"): "int_of_float", ("int", "uint"): "int_wrap", ("uint", "float"): "uint_of_float",
          ("uint", "int"): "uint_wrap", ("uint", "uint"): "uint_wrap", ("uint", "bool"): "uint_wrap"}


def _constant_int(node):
    """The value of an int literal, or of minus one, else None."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _constant_int(node.operand)
        return None if value is None else -value
    if isinstance(node, ast.Constant) and type(node.value) is int:
        return node.value
    return None


def _vertex_results(interface):
    """What a vertex shader returns, in order: {name: type} of gl_Position, gl_PointSize if it writes it, its
    varyings."""
    return {"gl_Position": "vec4", **({"gl_PointSize": "float"} if interface.writes_point_size else {}),
            **{v.name: v.type for v in interface.outputs}}


def _outputs_described(interface):
    colours = interface.colours
    if len(colours) == 1:
        return f"a {colours[0].type}"
    return f"its outputs ({', '.join(f'{v.name}: {v.type}' for v in colours)})"


def _always_returns(body):
    """Whether a block ends every path with a return or a discard() (loops are not followed)."""
    if not body:
        return False
    last = body[-1]
    if isinstance(last, ast.Return):
        return True
    if isinstance(last, ast.Expr) and isinstance(last.value, ast.Call) and getattr(last.value.func, "id", "") == "discard":
        return True
    if isinstance(last, ast.If):
        return _always_returns(last.body) and _always_returns(last.orelse)
    if isinstance(last, ast.While) and isinstance(last.test, ast.Constant) and last.test.value is True:
        return True
    return False

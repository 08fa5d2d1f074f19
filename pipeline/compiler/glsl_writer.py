"""Python shaders translated to GLSL 3.30 core: `glsl_source(vertex_shader, fragment_shader)` gives the two
sources moderngl compiles, so one Python source is drawn by both pipelines.

The translation follows the type checker (typecheck.py), so whatever the emulator compiles translates, and
what cannot be translated was refused there, in both pipelines. Expressions keep the tree as written (Mesa
regroups it as the emulator does, compiler/reassociate.py); GLSL's implicit int -> float conversions are
written out as float(...) (vec3(...) for an ivec3), a literal standing for a uint as 7u; float literals are written as the float32 value the emulator uses, in the
shortest decimal that reads back as it. The user's names are kept, except a local or helper whose name
GLSL reserves (builtins.RESERVED_WORDS) or an output takes, which gets a `_1` suffix (gl_Position: position)."""
import ast
import builtins
import os

import numpy as np

from ..shading import types as shading_types
from ..shading.types import array_parts
from ..shading.qualifiers import discard
from . import typecheck
from .builtins import BY_OBJECT, is_reserved
from .interface import DEFAULT_COLOUR
from .errors import ShaderCompileError
from .link import link

# Python operator -> (GLSL spelling, precedence): higher binds tighter (GLSL 3.30 section 5.1). GLSL's
# bit operators bind looser than its comparisons, Python's tighter: the tree is kept, parentheses follow.
_BINARY = {ast.Add: ("+", 10), ast.Sub: ("-", 10), ast.Mult: ("*", 11), ast.Div: ("/", 11),
           ast.FloorDiv: ("/", 11), ast.Mod: ("%", 11), ast.LShift: ("<<", 9), ast.RShift: (">>", 9),
           ast.BitAnd: ("&", 6), ast.BitXor: ("^", 5), ast.BitOr: ("|", 4)}
_COMPARE = {ast.Lt: ("<", 8), ast.LtE: ("<=", 8), ast.Gt: (">", 8), ast.GtE: (">=", 8),
            ast.Eq: ("==", 7), ast.NotEq: ("!=", 7)}
_BOOL = {ast.And: ("&&", 3), ast.Or: ("||", 1)}
_BIT_OPERATORS = (ast.LShift, ast.RShift, ast.BitAnd, ast.BitXor, ast.BitOr)
_UNARY, _POSTFIX, _CONDITIONAL = 12, 13, 0
_INDENT = "    "


def glsl_source(vertex_shader, fragment_shader):
    """(vertex GLSL, fragment GLSL): GLSL 3.30 core source for a pair of Python shader functions."""
    program = link(vertex_shader, fragment_shader)
    interpolation = {v.name: v.interpolation for v in program.varyings}
    return (_Stage(program.vertex, typecheck.check(program.vertex), interpolation).source(),
            _Stage(program.fragment, typecheck.check(program.fragment), interpolation).source())


def _literal(value, type_name):
    parts = array_parts(type_name)
    if parts is not None:                                       # a module array: float[3](0.1, 0.2, 0.7)
        return f"{type_name}({', '.join(_literal(v, parts[0]) for v in value)})"
    if type_name == "bool":
        return "true" if value else "false"
    if type_name == "int":
        return str(int(value))
    if type_name == "uint":
        return f"{int(value)}u"
    if type_name == "float":
        number = np.float32(value)
        if not np.isfinite(number):
            raise ShaderCompileError(f"{value!r}: GLSL has no literal for an infinity or a NaN")
        text = str(number)
        return text if any(c in text for c in ".e") else text + ".0"
    components = [_literal(c, shading_types.component_type(type_name)) for c in value._c]
    return f"{type_name}({', '.join(components)})"


def _where(function):
    path = function.__code__.co_filename
    relative = os.path.relpath(path)
    return f"{path if relative.startswith('..') else relative}:{function.__code__.co_firstlineno}"


class _Stage:
    """One shader's GLSL: its interface, its helpers (callees first) and main()."""

    def __init__(self, interface, types, interpolation):
        self.interface, self.types, self.interpolation = interface, types, interpolation
        self.taken = set()
        for function_types in [types.shader, *types.helpers]:
            self.taken |= {n.id for n in ast.walk(function_types.tree) if isinstance(n, ast.Name)}
            self.taken |= {name for name, _ in function_types.parameters}
        self.taken |= {v.name for v in interface.outputs}
        self.taken |= {v.name for v in interface.colours}
        # a lone output annotated by its type alone is the writer's to name; named outputs keep their names
        self.colours = [self._fresh(v.name) if v.name == DEFAULT_COLOUR else v.name for v in interface.colours]
        self.helper_names = {}
        for helper in types.helpers:
            name = helper.function.__name__
            if name not in self.helper_names:
                self.helper_names[name] = self._fresh(name) if is_reserved(name) else name

    def _fresh(self, stem):
        """`stem`, or stem_1, stem_2, ...: a name no other in the shader has and GLSL allows."""
        stem = stem.removeprefix("gl_").replace("__", "_").rstrip("_") or "value"
        name, count = stem, 0
        while name in self.taken or is_reserved(name):
            count += 1
            name = f"{stem}_{count}"
        self.taken.add(name)
        return name

    def source(self):
        interface = self.interface
        kind = interface.kind
        lines = ["#version 330"]
        if any(_calls(t, "fma") for t in [self.types.shader, *self.types.helpers]):
            lines.append("#extension GL_ARB_gpu_shader5 : require  // fma()")
        lines.append(f"// {kind} shader {interface.function.__qualname__} ({_where(interface.function)}), "
                     "translated by pipeline.glsl_source")
        for variable in interface.attributes:
            qualifier = _qualifier(self.interpolation.get(variable.name, "smooth")) if kind == "fragment" else ""
            lines.append(f"{qualifier}in {variable.type} {variable.name};")
        for name, cls in self.types.structs.items():
            members = "".join(f"\n{_INDENT}{_declared(t, m)};" for m, t in cls.glsl_members)
            lines.append(f"struct {name} {{{members}\n}};")
        for variable in interface.uniforms:
            lines.append(f"uniform {_declared(variable.type, variable.name)};")
        for variable in interface.outputs:
            lines.append(f"{_qualifier(variable.interpolation)}out {variable.type} {variable.name};")
        for location, (variable, name) in enumerate(zip(interface.colours, self.colours)):
            lines.append(f"layout(location = {location}) out {variable.type} {name};")
        for helper in self.types.helpers:
            lines += ["", *_Function(self, helper).lines()]
        lines += ["", *_Function(self, self.types.shader).lines()]
        return "\n".join(lines) + "\n"


def _targets(node):
    """The targets a statement assigns."""
    if isinstance(node, ast.Assign):
        return [t for target in node.targets for t in (target.elts if isinstance(target, ast.Tuple) else [target])]
    if isinstance(node, (ast.AugAssign, ast.AnnAssign, ast.For)):
        return [node.target]
    return []


def _root(target):
    """The variable an assignment target writes: c for c, c.x, c[i] or m[1][2]."""
    while not isinstance(target, ast.Name):
        target = target.value
    return target.id


def _declared(type_name, name):
    """`vec3 name`, or `vec3 name[4]` for an array (GLSL 4.1.9)."""
    parts = array_parts(type_name)
    return f"{parts[0]} {name}[{parts[1]}]" if parts else f"{type_name} {name}"


def _qualifier(interpolation):
    return "" if interpolation == "smooth" else f"{interpolation} "


def _calls(function_types, name):
    return any(isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and id(n) not in function_types.calls
               and getattr(BY_OBJECT.get(id(function_types.function.__globals__.get(n.func.id))), "name", None) == name
               for n in ast.walk(function_types.tree))


class _Function:
    """One function's GLSL text, from its typed tree."""

    def __init__(self, stage, types):
        self.stage, self.types = stage, types
        self.kind = types.kind
        self.names = {}
        self.direct = self._outputs_written_directly() if self.kind == "vertex" else set()
        parameters = {name for name, _ in types.parameters}
        written = {_root(target) for node in ast.walk(types.tree) for target in _targets(node)}
        # main()'s parameters are GLSL's read-only attributes, varyings and uniforms: one it writes is copied
        self.copied = [name for name, _ in types.parameters if self.kind != "helper" and name in written
                       and name not in stage.interface.builtins]
        for name in [*(n for n, _ in types.parameters), *types.variables]:
            is_global = self.kind != "helper" and name in parameters and name not in self.copied
            clash = is_reserved(name) or (self.kind != "helper" and name in {
                v.name for v in stage.interface.outputs + stage.interface.colours})
            renamed = (clash and not is_global and name not in self.direct) or name in self.copied
            self.names[name] = stage._fresh(name) if renamed else name
        self.hoisted = [name for name, statement in types.variables.items()
                        if types.first_assignment[name] not in types.tree.body and name not in self.direct
                        and not isinstance(types.first_assignment[name], ast.For)
                        and not self._local_to_its_block(name)]

    def _local_to_its_block(self, name):
        """Whether a variable first assigned inside a block can be declared there: its first assignment is a
        statement of that block itself (so it runs, in every pass of a loop, before what follows it) and
        every other use of the name comes after it, within the block."""
        first = self.types.first_assignment[name]
        for node in ast.walk(self.types.tree):
            for block in (getattr(node, "body", None), getattr(node, "orelse", None)):
                if isinstance(block, list) and first in block:
                    after = block[block.index(first):]
                    inside = {id(n) for statement in after for n in ast.walk(statement)}
                    return all(id(n) in inside for n in ast.walk(self.types.tree)
                               if isinstance(n, ast.Name) and n.id == name)
        return False

    def _outputs_written_directly(self):
        """The vertex shader's locals named after the output every return gives them to (`gl_Position = ...`,
        `return gl_Position, ...`): in GLSL they are that output."""
        names = ["gl_Position", *(v.name for v in self.stage.interface.outputs)]
        returns = [node.value for node in ast.walk(self.types.tree) if isinstance(node, ast.Return)]
        values = [value.elts if isinstance(value, ast.Tuple) else [value] for value in returns]
        return {name for index, name in enumerate(names) if name in self.types.variables
                and all(isinstance(v[index], ast.Name) and v[index].id == name for v in values)}

    def lines(self):
        types = self.types
        function = types.function
        header = [f"// {function.__qualname__} ({_where(function)})"]
        if self.kind == "helper":
            returns = types.returns or "void"
            parameters = ", ".join(_declared(t, self.names[n]) for n, t in types.parameters)
            signature = f"{returns} {self.stage.helper_names[function.__name__]}({parameters})"
        else:
            header, signature = [], "void main()"                   # the file's first comment names it
        parameters = dict(types.parameters)
        body = [f"{_INDENT}{_declared(parameters[name], self.names[name])} = {name};" for name in self.copied]
        body += [f"{_INDENT}{_declared(types.variables[name], self.names[name])};" for name in self.hoisted]
        body += self.block(types.tree.body, 1)
        if self.kind != "helper" and body and body[-1] == f"{_INDENT}return;":
            body.pop()                                               # main() ends there anyway
        return [*header, signature + " {", *body, "}"]

    # --- statements ---

    def block(self, statements, depth):
        out = []
        for statement in statements:
            out += self.statement(statement, depth)
        return out

    def statement(self, node, depth):
        pad = _INDENT * depth
        if isinstance(node, ast.Expr):
            value = node.value
            if isinstance(value, ast.Constant):
                return []                                    # a docstring
            name = getattr(value.func, "id", None) if isinstance(value, ast.Call) else None
            if name is not None and name not in self.names and self.resolve(name) is discard:
                return [f"{pad}discard;"]
            if name == "print":
                return [f"{pad}// {ast.unparse(value)}  (printed in the emulator only)"]
            return [f"{pad}{self.expression(value)};"]
        if isinstance(node, ast.Pass):
            return []
        if isinstance(node, ast.Break):
            return [f"{pad}break;"]
        if isinstance(node, ast.Continue):
            return [f"{pad}continue;"]
        if isinstance(node, ast.Assign):
            target, value = node.targets[0], node.value
            if isinstance(target, ast.Tuple):
                return self.tuple_assignment(node, target, value, pad)
            return [f"{pad}{self.assigned(target, node)}{self.expression(value)};"]
        if isinstance(node, ast.AnnAssign):
            declaration = self.declaration(node.target.id, node)
            if node.value is None:
                return [f"{pad}{declaration[:-3]};"] if declaration.count(" ") == 2 else []
            return [f"{pad}{declaration}{self.expression(node.value)};"]
        if isinstance(node, ast.AugAssign):
            symbol = _BINARY[type(node.op)][0]
            return [f"{pad}{self.expression(node.target)} {symbol}= {self.expression(node.value)};"]
        if isinstance(node, ast.If):
            return self.if_statement(node, depth, pad)
        if isinstance(node, ast.While):
            return [f"{pad}while ({self.expression(node.test)}) {{", *self.block(node.body, depth + 1), f"{pad}}}"]
        if isinstance(node, ast.For):
            return self.for_statement(node, depth, pad)
        if isinstance(node, ast.Return):
            return self.return_statement(node, pad)
        raise ShaderCompileError(f"cannot translate {type(node).__name__} (line {node.lineno})")

    def declaration(self, name, statement):
        """`type name = ` where the statement first assigns a variable of the function's body, else `name = `."""
        renamed = self.names[name]
        if self.types.first_assignment.get(name) is statement and name not in self.hoisted + list(self.direct):
            return f"{_declared(self.types.variables[name], renamed)} = "
        return f"{renamed} = "

    def tuple_assignment(self, node, target, value, pad):
        if isinstance(value, ast.Call):          # fraction, whole = modf(x): GLSL's out parameter takes whole
            fraction, whole = target.elts
            declaration = self.declaration(whole.id, node)
            declare = [f"{pad}{declaration[:-3]};"] if declaration != f"{self.names[whole.id]} = " else []
            return declare + [f"{pad}{self.assigned(fraction, node)}{self.callee(value)}"
                              f"({self.expression(value.args[0])}, {self.names[whole.id]});"]
        # a, b = x, y reads every value before assigning any: through temporaries where a value reads a target
        targets = {_root(element) for element in target.elts}
        if not any(isinstance(n, ast.Name) and n.id in targets for v in value.elts for n in ast.walk(v)):
            return [f"{pad}{self.assigned(element, node)}{self.expression(expression)};"
                    for element, expression in zip(target.elts, value.elts)]
        out, temporaries = [], []
        for element, expression in zip(target.elts, value.elts):
            temporary = self.stage._fresh(f"{_root(element)}_new")
            temporaries.append(temporary)
            out.append(f"{pad}{_declared(self.types.type_of(expression), temporary)} = {self.expression(expression)};")
        for element, temporary in zip(target.elts, temporaries):
            out.append(f"{pad}{self.assigned(element, node)}{temporary};")
        return out

    def assigned(self, target, statement):
        """`type name = `, `name = ` or `c.xy = `: the left of an assignment."""
        if isinstance(target, ast.Name):
            return self.declaration(target.id, statement)
        return f"{self.expression(target)} = "

    def if_statement(self, node, depth, pad):
        out = [f"{pad}if ({self.expression(node.test)}) {{", *self.block(node.body, depth + 1)]
        while len(node.orelse) == 1 and isinstance(node.orelse[0], ast.If):
            node = node.orelse[0]
            out += [f"{pad}}} else if ({self.expression(node.test)}) {{", *self.block(node.body, depth + 1)]
        if node.orelse:
            out += [f"{pad}}} else {{", *self.block(node.orelse, depth + 1)]
        return out + [f"{pad}}}"]

    def for_statement(self, node, depth, pad):
        arguments = node.iter.args
        start, stop, step = ("0", *arguments, "1")[:3] if len(arguments) == 1 else (*arguments, "1")[:3]
        start = start if isinstance(start, str) else self.expression(start)
        step_value = typecheck._constant_int(step) if not isinstance(step, str) else 1
        stop_text = self.expression(stop)
        out = []
        assigned = {n.id for s in node.body for n in ast.walk(s) if isinstance(n, ast.Name) and not isinstance(n.ctx, ast.Load)}
        if assigned & {n.id for n in ast.walk(stop) if isinstance(n, ast.Name)}:
            bound = self.stage._fresh(f"{node.target.id}_stop")     # range() reads its bound once
            out.append(f"{pad}int {bound} = {stop_text};")
            stop_text = bound
        counter = self.names[node.target.id]
        test = f"{counter} < {stop_text}" if step_value > 0 else f"{counter} > {stop_text}"
        increment = f"{counter}++" if step_value == 1 else f"{counter} += {step_value}"
        return out + [f"{pad}for (int {counter} = {start}; {test}; {increment}) {{", *self.block(node.body, depth + 1),
                      f"{pad}}}"]

    def return_statement(self, node, pad):
        if self.kind == "helper":
            return [f"{pad}return;" if node.value is None else f"{pad}return {self.expression(node.value)};"]
        values = node.value.elts if isinstance(node.value, ast.Tuple) else [node.value]
        names = self.stage.colours if self.kind == "fragment" else ["gl_Position", *(
            ["gl_PointSize"] if self.stage.interface.writes_point_size else []),
            *(v.name for v in self.stage.interface.outputs)]
        return [*(f"{pad}{name} = {self.expression(value)};" for name, value in zip(names, values)
                  if name not in self.direct), f"{pad}return;"]

    # --- expressions ---

    def expression(self, node, parent=-1, right=False):
        to = self.types.converted.get(typecheck.position(node))
        if to is not None and self.types.type_of(node) != to:     # an int or uint (vector) where a float one goes
            if isinstance(node, ast.Constant):
                return _literal(node.value, to)                        # 4 where a float goes: 4.0
            return f"{to}({self.term(node)[0]})"
        text, precedence = self.term(node)
        if precedence < parent or (right and precedence == parent):
            return f"({text})"
        return text

    def term(self, node):
        """(GLSL text, precedence) of an expression."""
        if isinstance(node, ast.Constant):
            return _literal(node.value, self.types.type_of(node)), _POSTFIX
        if isinstance(node, ast.Name):
            if node.id in self.names:
                return self.names[node.id], _POSTFIX
            return _literal(self.resolve(node.id), self.types.type_of(node)), _POSTFIX
        if isinstance(node, ast.Attribute):
            if id(node.value) not in self.types.expressions:        # a module's constant, e.g. math.pi
                module = self.resolve(node.value.id)
                return _literal(getattr(module, node.attr), self.types.type_of(node)), _POSTFIX
            return f"{self.expression(node.value, _POSTFIX)}.{node.attr}", _POSTFIX
        if isinstance(node, ast.Subscript):
            return f"{self.expression(node.value, _POSTFIX)}[{self.expression(node.slice)}]", _POSTFIX
        if isinstance(node, ast.UnaryOp):
            symbol = {ast.Not: "!", ast.USub: "-", ast.UAdd: "+", ast.Invert: "~"}[type(node.op)]
            operand = self.expression(node.operand, _UNARY)
            if isinstance(node.operand, ast.UnaryOp) or operand.startswith(("-", "+")):
                operand = f"({operand})"                          # never -- or ++
            return f"{symbol}{operand}", _UNARY
        if isinstance(node, ast.BinOp):
            symbol, precedence = _BINARY[type(node.op)]
            left, right = (self.expression(child, self._bracketing(node, child, precedence), right=child is node.right)
                           for child in (node.left, node.right))
            return f"{left} {symbol} {right}", precedence
        if isinstance(node, ast.Compare):
            symbol, precedence = _COMPARE[type(node.ops[0])]
            return (f"{self.expression(node.left, precedence + 1)} {symbol} "
                    f"{self.expression(node.comparators[0], precedence + 1)}"), precedence
        if isinstance(node, ast.BoolOp):
            symbol, precedence = _BOOL[type(node.op)]
            return f" {symbol} ".join(self.expression(v, precedence + 1) for v in node.values), precedence
        if isinstance(node, ast.IfExp):
            return (f"{self.expression(node.test, _CONDITIONAL + 1)} ? {self.expression(node.body, _CONDITIONAL + 1)}"
                    f" : {self.expression(node.orelse, _CONDITIONAL)}"), _CONDITIONAL
        if isinstance(node, ast.Call):
            if isinstance(node.func, ast.Name) and node.func.id == "len" and node.func.id not in self.names:
                return f"{self.expression(node.args[0], _POSTFIX)}.length()", _POSTFIX
            return f"{self.callee(node)}({', '.join(self.expression(a) for a in node.args)})", _POSTFIX
        raise ShaderCompileError(f"cannot translate {ast.unparse(node)} (line {node.lineno})")

    @staticmethod
    def _bracketing(node, child, precedence):
        """The precedence a child must beat to go without parentheses: for the bit and shift operators, any
        other operation is bracketed, for the reader (`h ^ (h << 7)`), though GLSL would not need it."""
        if type(node.op) in _BIT_OPERATORS and isinstance(child, ast.BinOp) and type(child.op) is not type(node.op):
            return _POSTFIX
        return precedence

    def resolve(self, name):
        """What a name the function does not assign means, as Python finds it: closure, module, built-ins."""
        function = self.types.function
        closure = dict(zip(function.__code__.co_freevars, (c.cell_contents for c in function.__closure__ or ())))
        for namespace in (closure, function.__globals__, vars(builtins)):
            if name in namespace:
                return namespace[name]
        raise KeyError(name)

    def callee(self, node):
        if typecheck.position(node) in self.types.arrays:
            return self.types.type_of(node)                          # float[4](...)
        if id(node) in self.types.calls:
            return self.stage.helper_names[self.types.calls[id(node)].function.__name__]
        target = self.resolve(node.func.id)
        builtin = BY_OBJECT.get(id(target))
        if builtin is not None:
            return builtin.spelling
        return shading_types.type_name_of(target)                   # a constructor or conversion: vec3, Light

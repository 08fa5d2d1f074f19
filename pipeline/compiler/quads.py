"""A fragment shader that reads other pixels of its 2x2 quad (dFdx, dFdy, fwidth, and texture(), whose level
of detail comes from the quad's coordinates) rewritten to shade the quad's four pixels in lockstep, as
llvmpipe's SIMD lanes do (lp_bld_quad.c; notes/llvmpipe-derivatives-lod.md).

Lanes: 0 = (x, y), 1 = (x + 1, y), 2 = (x, y + 1), 3 = (x + 1, y + 1) for a quad at even x and y (GL window
coordinates: lane 0 is llvmpipe's "top left", the lower row in GL). Every local and input becomes four
variables, one per lane; uniforms and module values stay shared. The semantics are those of Mesa's SSA form,
in which llvmpipe runs the shader:

  - straight-line code computes every lane (helper pixels included, whose inputs are extrapolated);
  - `if`: both branches are computed for all lanes (a branch no lane takes is skipped: nothing of it can be
    seen), and each variable assigned in them is merged per lane afterwards, as llvmpipe's masked stores merge
    NIR's phis: the branch's value in the lanes that took it, the value from before in the others;
  - loops run while a lane of the enclosing mask still runs them; at the end of an iteration the variables
    they carry keep their values in the lanes that have left (break, or earlier iterations), as llvmpipe's
    masked stores do; `continue` takes a lane's values at that point;
  - `return` fixes a lane's colour; the lane then leaves loops, and later code no longer changes it (NIR
    puts what follows a return under a branch); `discard()` marks the lane dead: it runs on, but takes no part
    in a loop from the end of the iteration it was killed in, or from the start of a loop entered after
    (measured on llvmpipe: its loop counters stop there).

dFdx(e) is e[1] - e[0] in lanes 0 and 1 and e[3] - e[2] in lanes 2 and 3; dFdy(e) is e[2] - e[0] in lanes 0 and
2 and e[3] - e[1] in lanes 1 and 3; fwidth(e) = abs(dFdx(e)) + abs(dFdy(e)) (lp_bld_quad.c, NIR's lowering).

texture(), textureProj and their Offset forms take each lane's rho from the quad's coordinates (quad_rho2: in 2D one per quad, from
lanes 0, 1 and 2, lp_build_rho; a cube's per lane) and look up in each lane.
A helper that makes such calls (itself or through its helpers) is rewritten too, and called with the lanes'
mask. The function made of a fragment shader takes the four lanes' inputs (lane 0's, then lane 1's, ...) then
the uniforms, and returns (colour, alive) of each lane, one after another."""
import ast
from copy import deepcopy

LANES = 4
IMPLICIT_LOOKUPS = ("texture", "textureProj", "textureOffset", "textureProjOffset")   # lod from the quad
# the built-ins whose value in a lane reads the quad's other lanes
CROSS_LANE = ("dFdx", "dFdy", "fwidth") + IMPLICIT_LOOKUPS
HELPER = "helper"            # what cross_lane() says of a call to a helper that makes cross-lane calls
_DX = ((0, 1), (0, 1), (2, 3), (2, 3))                 # per lane: the lanes dFdx subtracts (minuend second)
_DY = ((0, 2), (1, 3), (0, 2), (1, 3))


def needs_quads(builtins_called):
    return any(name in builtins_called for name in CROSS_LANE)


def _name(identifier, load=True):
    return ast.Name(identifier, ast.Load() if load else ast.Store())


def _assign(target, value):
    return ast.Assign([_name(target, load=False)], value)


def _select(condition, if_true, if_false):
    return ast.IfExp(condition, if_true, if_false)


def _any(names):
    return ast.BoolOp(ast.Or(), [_name(n) for n in names])


def _assigned(statements):
    """The names the statements assign (at any depth), in order of appearance."""
    found = []
    for statement in statements:
        for node in ast.walk(statement):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store) and node.id not in found:
                found.append(node.id)
    return found


def _leaves(statements):
    """Whether the statements may end a lane's run of the enclosing block early (break, continue, return)."""
    for statement in statements:
        for node in ast.walk(statement):
            if isinstance(node, (ast.Break, ast.Continue, ast.Return)):
                return True
    return False


def _is_discard(node):
    return isinstance(node, ast.Expr) and isinstance(node.value, ast.Call) and \
        isinstance(node.value.func, ast.Name) and node.value.func.id == "discard"


class _Loop:
    """The lanes' state of the innermost loop: which lanes still run it, which continued this iteration, and
    the values a lane keeps when it leaves (`saved`) or continues (`continued_values`)."""

    def __init__(self, active, continued, carried, saved, continued_values):
        self.active, self.continued, self.carried = active, continued, carried
        self.saved, self.continued_values = saved, continued_values


class QuadShader:
    """Rewrites the FunctionDef of a fragment shader (as compiler/transform.py has rewritten it) into its
    lockstep form; `cross_lane(call)` names the cross-lane built-in a call makes, else None; `names` gives the
    pipeline's objects and fresh names (transform._PipelineNames)."""

    def __init__(self, definition, inputs, variables, zero_of, cross_lane, names, error, returns="vec4",
                 helper=False):
        self.definition, self.cross_lane, self.names, self._error = definition, cross_lane, names, error
        self.inputs, self.variables, self.zero_of = inputs, variables, zero_of
        self.returns, self.helper = returns, helper
        self.per_lane = set(inputs) | set(_assigned(definition.body)) | {
            n.target.id for n in ast.walk(definition) if isinstance(n, ast.For)}
        self.lane_names = {}
        self.result = [names.fresh("colour") for _ in range(LANES)]
        self.alive = [names.fresh("alive") for _ in range(LANES)]
        self.done = [names.fresh("done") for _ in range(LANES)]
        self.killed = [names.fresh("killed") for _ in range(LANES)]
        self.loop = None

    # -- names
    def lane(self, identifier, k):
        key = (identifier, k)
        if key not in self.lane_names:
            self.lane_names[key] = self.names.fresh(f"{identifier}_lane{k}")
        return self.lane_names[key]

    def in_lane(self, expression, k):
        """The expression as lane k computes it: every per-lane name replaced by lane k's."""
        copy = deepcopy(expression)
        for node in ast.walk(copy):
            if isinstance(node, ast.Name) and node.id in self.per_lane:
                node.id = self.lane(node.id, k)
        return copy

    def error(self, node, what):
        return self._error(node.lineno, what)

    # -- the function
    def rewrite(self):
        """The function in lockstep. A fragment shader's takes each lane's inputs, then the uniforms, and returns
        each lane's (colour, alive); a helper's takes the lanes' mask, alive and killed flags, then each lane's
        arguments, and returns each lane's result (if it has one), then the alive and killed flags."""
        definition = self.definition
        body = [] if self.returns is None else [_assign(self.result[k], self.zero_of(self.returns))
                                                for k in range(LANES)]
        if not self.helper:
            body += [_assign(self.alive[k], ast.Constant(True)) for k in range(LANES)]
            body += [_assign(self.killed[k], ast.Constant(False)) for k in range(LANES)]
        body += [_assign(self.done[k], ast.Constant(False)) for k in range(LANES)]
        for variable, type_name in self.variables.items():    # every local defined from the start, so that
            if variable not in self.inputs:                   # merges can read it
                body += [_assign(self.lane(variable, k), self.zero_of(type_name)) for k in range(LANES)]
        if self.helper:
            mask = [self.names.fresh(f"mask{k}") for k in range(LANES)]
        else:
            mask, compute = self.materialize([ast.Constant(True)] * LANES, "mask")
            body += compute
        body += self.block(definition.body, mask, set(self.inputs) | set(self.variables))
        arguments = definition.args
        lane_arguments = [ast.arg(self.lane(a.arg, k)) for k in range(LANES) for a in arguments.args
                          if a.arg in self.inputs]
        if self.helper:
            results = [ast.Constant(None)] * LANES if self.returns is None else [_name(r) for r in self.result]
            body.append(ast.Return(ast.Tuple(results + [_name(n) for n in self.alive + self.killed], ast.Load())))
            lane_arguments = [ast.arg(n) for n in mask + self.alive + self.killed] + lane_arguments
        else:
            body.append(ast.Return(ast.Tuple([_name(n) for k in range(LANES) for n in (self.result[k], self.alive[k])],
                                             ast.Load())))
        shared = [a for a in arguments.args if a.arg not in self.inputs]
        definition.args = ast.arguments(posonlyargs=[], args=lane_arguments + shared, vararg=None,
                                        kwonlyargs=arguments.kwonlyargs, kw_defaults=arguments.kw_defaults,
                                        kwarg=None, defaults=[])
        definition.body = body
        return definition

    def materialize(self, expressions, stem):
        """Names holding four per-lane values, and the statements that compute them."""
        names = [self.names.fresh(f"{stem}{k}") for k in range(LANES)]
        return names, [_assign(n, e) for n, e in zip(names, expressions)]

    def current(self, mask):
        """The mask of the lanes that still run here: those of `mask` that have not returned, discarded, left
        or continued the innermost loop."""
        expressions = []
        for k in range(LANES):
            parts = [_name(mask[k]), ast.UnaryOp(ast.Not(), _name(self.done[k]))]
            if self.loop is not None:
                parts += [_name(self.loop.active[k]), ast.UnaryOp(ast.Not(), _name(self.loop.continued[k]))]
            expressions.append(ast.BoolOp(ast.And(), parts))
        return self.materialize(expressions, "mask")

    # -- statements
    def block(self, statements, mask, defined):
        out = []
        for statement in statements:
            out += self.statement(statement, mask, defined)
            if isinstance(statement, (ast.Return, ast.Break, ast.Continue)):
                break                                  # the rest of the block is not reached
            if isinstance(statement, (ast.If, ast.While, ast.For)) and _leaves([statement]):
                mask, update = self.current(mask)
                out += update
        return out

    def statement(self, node, mask, defined):
        if isinstance(node, ast.Assign):
            return self.assignment(node, mask, defined)
        if isinstance(node, ast.AugAssign):
            value = ast.copy_location(ast.BinOp(_name(node.target.id), node.op, node.value), node)
            return self.assignment(ast.copy_location(ast.Assign([_name(node.target.id, False)], value), node),
                                   mask, defined)
        if isinstance(node, ast.AnnAssign):
            if node.value is None:
                return []
            return self.assignment(ast.copy_location(ast.Assign([node.target], node.value), node), mask, defined)
        if isinstance(node, ast.If):
            return self.if_statement(node, mask, defined)
        if isinstance(node, ast.While):
            return self.while_statement(node, mask, defined)
        if isinstance(node, ast.For):
            return self.for_statement(node, mask, defined)
        if isinstance(node, ast.Return):
            return self.return_statement(node, mask)
        if isinstance(node, ast.Break):
            return self.leave_loop(mask, "break")
        if isinstance(node, ast.Continue):
            return self.leave_loop(mask, "continue")
        if _is_discard(node):         # the lane is not written; it runs on, but no longer runs loops
            return [_assign(self.alive[k], ast.BoolOp(ast.And(), [_name(self.alive[k]), ast.UnaryOp(
                ast.Not(), _name(mask[k]))])) for k in range(LANES)] + [
                _assign(self.killed[k], ast.BoolOp(ast.Or(), [_name(self.killed[k]), _name(mask[k])]))
                for k in range(LANES)]
        if isinstance(node, ast.Pass):
            return []
        if isinstance(node, ast.Expr):                 # a call made for its effect (debug mode): in each lane
            hoisted, value = self.hoist(node.value, mask)
            return hoisted + [ast.Expr(self.in_lane(value, k)) for k in range(LANES)]
        raise self.error(node, f"{type(node).__name__} statements are not supported in a fragment shader that "
                               "uses derivatives or texture()")

    def assignment(self, node, mask, defined):
        hoisted, value = self.hoist(node.value, mask)
        out = list(hoisted)
        for k in range(LANES):
            out.append(ast.Assign([self.in_lane(t, k) for t in node.targets], self.in_lane(value, k)))
        defined.update(_assigned([node]))
        return out

    def if_statement(self, node, mask, defined):
        hoisted, test = self.hoist(node.test, mask)
        out = list(hoisted)
        condition, compute = self.materialize([self.in_lane(test, k) for k in range(LANES)], "condition")
        out += compute
        then_mask, compute = self.materialize([ast.BoolOp(ast.And(), [_name(m), _name(c)])
                                               for m, c in zip(mask, condition)], "mask")
        out += compute
        else_mask, compute = self.materialize([ast.BoolOp(ast.And(), [_name(m), ast.UnaryOp(ast.Not(), _name(c))])
                                               for m, c in zip(mask, condition)], "mask")
        out += compute
        then_body = self.block(node.body, then_mask, set(defined))
        else_body = self.block(node.orelse, else_mask, set(defined))
        # each variable a branch may change, merged per lane afterwards as llvmpipe's masked stores of NIR's
        # phis merge it: the branch's value in the lanes that took it, the value before elsewhere
        changed = [v for v in _assigned(node.body + node.orelse) if v in defined]
        before = {v: self.materialize([_name(self.lane(v, k)) for k in range(LANES)], f"{v}_before")
                  for v in changed}
        then_values = {v: [self.names.fresh(f"{v}_then{k}") for k in range(LANES)] for v in changed}
        for v in changed:
            out += before[v][1]
        out.append(ast.If(_any(then_mask), then_body or [ast.Pass()], []))
        for v in changed:
            out += [_assign(then_values[v][k], _name(self.lane(v, k))) for k in range(LANES)]
            out += [_assign(self.lane(v, k), _name(before[v][0][k])) for k in range(LANES)]
        if node.orelse:
            out.append(ast.If(_any(else_mask), else_body or [ast.Pass()], []))
        for v in changed:
            out += [_assign(self.lane(v, k), _select(_name(then_mask[k]), _name(then_values[v][k]), _select(
                _name(else_mask[k]), _name(self.lane(v, k)), _name(before[v][0][k])))) for k in range(LANES)]
        return out

    def loop_body(self, node, mask, defined, test, step, counter=None):
        """A loop over `test` (lane k's condition from lane_test(k), computed at each iteration's start, with
        its hoisted statements); `step` (statements) runs at each iteration's end for every lane, and changes
        the loop's `counter` (a for loop's)."""
        carried = [v for v in _assigned(node.body) if v in defined] + ([counter] if counter else [])
        active, compute = self.materialize([ast.BoolOp(ast.And(), [_name(m), ast.UnaryOp(ast.Not(), _name(d)),
                                                                  ast.UnaryOp(ast.Not(), _name(killed))])
                                            for m, d, killed in zip(mask, self.done, self.killed)], "active")
        out = list(compute)
        continued = [self.names.fresh(f"continued{k}") for k in range(LANES)]
        saved = {v: [self.names.fresh(f"{v}_saved{k}") for k in range(LANES)] for v in carried}
        continued_values = {v: [self.names.fresh(f"{v}_continued{k}") for k in range(LANES)] for v in carried}
        hoisted, lane_test = test
        iteration = list(hoisted)
        iteration += [_assign(active[k], ast.BoolOp(ast.And(), [_name(active[k]), lane_test(k)]))
                      for k in range(LANES)]
        iteration.append(ast.If(ast.UnaryOp(ast.Not(), _any(active)), [ast.Break()], []))
        for v in carried:
            iteration += [_assign(saved[v][k], _name(self.lane(v, k))) for k in range(LANES)]
            iteration += [_assign(continued_values[v][k], _name(self.lane(v, k))) for k in range(LANES)]
        iteration += [_assign(c, ast.Constant(False)) for c in continued]
        enclosing, self.loop = self.loop, _Loop(active, continued, carried, saved, continued_values)
        body_mask, compute = self.current(active)
        iteration += compute
        iteration += self.block(node.body, body_mask, set(defined) | set(carried))
        self.loop = enclosing
        for v in carried:                               # a lane that continued: its values at that point
            iteration += [_assign(self.lane(v, k), _select(_name(continued[k]), _name(continued_values[v][k]),
                                                           _name(self.lane(v, k)))) for k in range(LANES)]
        iteration += step
        iteration += [_assign(active[k], ast.BoolOp(ast.And(), [_name(active[k]), ast.UnaryOp(
            ast.Not(), _name(self.done[k])), ast.UnaryOp(ast.Not(), _name(self.killed[k]))])) for k in range(LANES)]
        for v in carried:                               # a lane that has left keeps the values it left with
            iteration += [_assign(self.lane(v, k), _select(_name(active[k]), _name(self.lane(v, k)),
                                                           _name(saved[v][k]))) for k in range(LANES)]
        out.append(ast.While(ast.Constant(True), iteration, []))
        return out

    def while_statement(self, node, mask, defined):
        if node.orelse:
            raise self.error(node, "while ... else has no GLSL meaning")
        hoisted, test = self.hoist(node.test, mask)
        return self.loop_body(node, mask, defined, (hoisted, lambda k: self.in_lane(test, k)), [])

    def for_statement(self, node, mask, defined):
        arguments = node.iter.args
        start, stop, step = (ast.Constant(0), arguments[0], ast.Constant(1)) if len(arguments) == 1 else \
            (arguments[0], arguments[1], arguments[2] if len(arguments) == 3 else ast.Constant(1))
        step_value = step.value if isinstance(step, ast.Constant) else None
        if not isinstance(step_value, int) or step_value == 0:
            raise self.error(node, "range()'s step must be a constant int other than 0")
        out = []
        hoisted, start = self.hoist(start, mask)
        out += hoisted
        hoisted, stop = self.hoist(stop, mask)
        out += hoisted
        counter = node.target.id
        bound, compute = self.materialize([self.in_lane(stop, k) for k in range(LANES)], f"{counter}_stop")
        out += compute + [_assign(self.lane(counter, k), self.in_lane(start, k)) for k in range(LANES)]
        defined.add(counter)
        comparison = ast.Lt() if step_value > 0 else ast.Gt()
        increment = [_assign(self.lane(counter, k), _call(self.names["int_wrap"], [
            ast.BinOp(_name(self.lane(counter, k)), ast.Add(), ast.Constant(step_value))])) for k in range(LANES)]
        test = ([], lambda k: ast.Compare(_name(self.lane(counter, k)), [comparison], [_name(bound[k])]))
        return out + self.loop_body(node, mask, defined, test, increment, counter)

    def leave_loop(self, mask, how):
        loop = self.loop
        out = []
        if how == "break":
            for v in loop.carried:
                out += [_assign(loop.saved[v][k], _select(_name(mask[k]), _name(self.lane(v, k)),
                                                          _name(loop.saved[v][k]))) for k in range(LANES)]
            out += [_assign(loop.active[k], ast.BoolOp(ast.And(), [_name(loop.active[k]), ast.UnaryOp(
                ast.Not(), _name(mask[k]))])) for k in range(LANES)]
        else:
            for v in loop.carried:
                out += [_assign(loop.continued_values[v][k], _select(_name(mask[k]), _name(self.lane(v, k)),
                                                                     _name(loop.continued_values[v][k])))
                        for k in range(LANES)]
            out += [_assign(loop.continued[k], ast.BoolOp(ast.Or(), [_name(loop.continued[k]), _name(mask[k])]))
                    for k in range(LANES)]
        return out

    def return_statement(self, node, mask):
        hoisted, value = self.hoist(node.value, mask) if node.value is not None else ([], None)
        out = list(hoisted)
        for k in range(LANES if value is not None else 0):
            running = ast.BoolOp(ast.And(), [_name(mask[k]), ast.UnaryOp(ast.Not(), _name(self.done[k]))])
            out.append(_assign(self.result[k], _select(running, self.in_lane(value, k), _name(self.result[k]))))
        out += [_assign(self.done[k], ast.BoolOp(ast.Or(), [_name(self.done[k]), _name(mask[k])]))
                for k in range(LANES)]
        return out

    # -- expressions
    def hoist(self, expression, mask):
        """(statements, expression): each cross-lane call in the expression (`mask`: the lanes running it)
        computed beforehand into a per-lane variable, innermost first, and replaced by it."""
        statements = []

        class Hoist(ast.NodeTransformer):
            def visit_Call(inner, node):
                inner.generic_visit(node)
                builtin = self.cross_lane(node)
                if builtin is None:
                    return node
                return _name(self.cross_lane_call(builtin, node, statements, mask))

        expression = Hoist().visit(deepcopy(expression))
        return statements, expression

    def cross_lane_call(self, builtin, node, statements, mask):
        result = self.names.fresh(builtin)
        self.per_lane.add(result)
        if builtin == HELPER:        # a helper in lockstep too: (results, alive, killed) = helper(mask, ...)
            arguments = [_name(n) for n in mask + self.alive + self.killed]
            arguments += [self.in_lane(a, k) for k in range(LANES) for a in node.args]
            targets = [_name(self.lane(result, k), False) for k in range(LANES)] + \
                [_name(n, False) for n in self.alive + self.killed]
            statements.append(ast.Assign([ast.Tuple(targets, ast.Store())], ast.Call(node.func, arguments, [])))
            return result
        if builtin in IMPLICIT_LOOKUPS:              # each lane's rho from the quad's coordinates (lp_build_rho)
            sampler, coordinate, *rest = node.args
            offset, bias = (rest[0], rest[1:]) if builtin.endswith("Offset") else (ast.Constant(0), rest)
            if builtin.startswith("textureProj"):       # nir_lower_tex: the coordinates times 1 / q first
                coordinate = _call(self.names["projected"], [sampler, coordinate])
            at, compute = self.materialize([self.in_lane(coordinate, k) for k in range(LANES)], "coordinate")
            statements += compute
            rho = [self.names.fresh("rho") for _ in range(LANES)]
            statements.append(ast.Assign([ast.Tuple([_name(r, False) for r in rho], ast.Store())], _call(
                self.names["quad_rho2"], [self.in_lane(sampler, 0)] + [_name(a) for a in at])))
            lookup = "quad_texture_biased" if bias else "quad_texture"
            statements += [_assign(self.lane(result, k), _call(self.names[lookup], [
                self.in_lane(sampler, k), _name(at[k]), _name(rho[k]), *(self.in_lane(b, k) for b in bias),
                self.in_lane(offset, k)])) for k in range(LANES)]
            return result
        value, compute = self.materialize([self.in_lane(node.args[0], k) for k in range(LANES)], "value")
        statements += compute

        def difference(pairs, k):
            first, second = pairs[k]
            return ast.BinOp(_name(value[second]), ast.Sub(), _name(value[first]))

        for k in range(LANES):
            if builtin == "dFdx":
                combined = difference(_DX, k)
            elif builtin == "dFdy":
                combined = difference(_DY, k)
            else:
                combined = ast.BinOp(_call(self.names["abs"], [difference(_DX, k)]), ast.Add(),
                                     _call(self.names["abs"], [difference(_DY, k)]))
            statements.append(_assign(self.lane(result, k), combined))
        return result


def _call(name, arguments):
    return ast.Call(_name(name), arguments, [])

"""The dialect's value types in Numba nopython mode: vec2-4 / mat2-4 are structs of float32, ivec2-4 /
uvec2-4 of int64 (holding 32-bit values, as a scalar int does), bvec2-4 of booleans (all kept in registers);
typing, data models, boxing, constructors, swizzles, indexing and operators are lowered straight to LLVM IR
in the same operation order as the Python classes of pipeline.shading.types (so the two modes agree bit for
bit)."""
import operator

from llvmlite import ir
from numba.core import cgutils, types
from numba.core.errors import TypingError
from numba.core.imputils import lower_builtin, lower_constant, lower_getattr_generic
from numba.core.typing.templates import (AbstractTemplate, AttributeTemplate, infer_getattr, infer_global,
                                         signature)
from numba.extending import NativeValue, box, models, register_model, typeof_impl, unbox

from ..kernels import jit  # noqa: F401  (before anything compiles: process-unique function names)
from . import integer
from .types import (_BVECS, _IVECS, _MATS, _UVECS, _VECS, _SIGNED_OPERATORS, _UNSIGNED_OPERATORS, _Value, _ctor_plan,
                    _swizzle, mat2, mat3, mat4, uint, vec2, vec3, vec4)

# ---------------------------------------------------------------------------
# Numba types
# ---------------------------------------------------------------------------


class VecType(types.Type):
    def __init__(self, n):
        self.n = n
        self.size = n
        self.pycls = _VECS[n]
        super().__init__(name=f"vec{n}")


class MatType(types.Type):
    def __init__(self, n):
        self.n = n
        self.dim = n
        self.size = n * n
        self.pycls = _MATS[n]
        super().__init__(name=f"mat{n}")


class BVecType(types.Type):
    def __init__(self, n):
        self.n = n
        self.size = n
        self.pycls = _BVECS[n]
        super().__init__(name=f"bvec{n}")


class IntVecType(types.Type):
    """ivecN (signed) and uvecN (unsigned): N int64 components holding 32-bit values."""
    def __init__(self, n, signed):
        self.n = n
        self.size = n
        self.signed = signed
        self.component = "int" if signed else "uint"
        self.pycls = (_IVECS if signed else _UVECS)[n]
        super().__init__(name=f"{'i' if signed else 'u'}vec{n}")


# each value type is a struct of its components (float32, int64 or boolean), kept in registers
COMPONENT = {VecType: types.float32, MatType: types.float32, IntVecType: types.int64, BVecType: types.boolean}


class _Components(models.StructModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, [(f"c{i}", COMPONENT[type(fe_type)]) for i in range(fe_type.size)])


for _type in COMPONENT:
    register_model(_type)(_Components)

VEC_T = {n: VecType(n) for n in (2, 3, 4)}
MAT_T = {n: MatType(n) for n in (2, 3, 4)}
BVEC_T = {n: BVecType(n) for n in (2, 3, 4)}
IVEC_T = {n: IntVecType(n, True) for n in (2, 3, 4)}
UVEC_T = {n: IntVecType(n, False) for n in (2, 3, 4)}
for _n in (2, 3, 4):
    _VECS[_n]._nbtype = VEC_T[_n]
    _MATS[_n]._nbtype = MAT_T[_n]
    _BVECS[_n]._nbtype = BVEC_T[_n]
    _IVECS[_n]._nbtype = IVEC_T[_n]
    _UVECS[_n]._nbtype = UVEC_T[_n]


@typeof_impl.register(_Value)
def _typeof_value(val, c):
    return type(val)._nbtype


def _is_val(t):
    return isinstance(t, (VecType, MatType))


def _is_num(t):
    return isinstance(t, (types.Number, types.Boolean))


def _tname(t):
    if isinstance(t, (VecType, MatType, BVecType, IntVecType)):
        return t.name
    if isinstance(t, types.Float):
        return "float" if t == types.float32 else str(t)
    return str(t)


# --- boxing / unboxing (so tests and uniforms can pass values in and out) ---

def _make_unbox(value_type):
    component = COMPONENT[value_type]

    @unbox(value_type)
    def _unbox(typ, obj, c):
        tupty = types.UniTuple(component, typ.size)
        tobj = c.pyapi.object_getattr_string(obj, "_c")
        native = c.unbox(tupty, tobj)
        c.pyapi.decref(tobj)
        arr = native.value
        val = _pack(c.context, c.builder, typ,
                    [c.builder.extract_value(arr, i) for i in range(typ.size)])
        return NativeValue(val, is_error=native.is_error)

    @box(value_type)
    def _box(typ, val, c):
        tupty = types.UniTuple(component, typ.size)
        tup = c.context.make_tuple(c.builder, tupty,
                                   [c.builder.extract_value(val, i) for i in range(typ.size)])
        tobj = c.box(tupty, tup)
        clsobj = c.pyapi.unserialize(c.pyapi.serialize_object(typ.pycls))
        res = c.pyapi.call(clsobj, tobj)
        c.pyapi.decref(tobj)
        c.pyapi.decref(clsobj)
        return res


for _type in COMPONENT:
    _make_unbox(_type)

# ---------------------------------------------------------------------------
# Numba lowering helpers
# ---------------------------------------------------------------------------


def _pack(context, builder, ty, comps):
    v = ir.Constant(context.get_value_type(ty), ir.Undefined)
    for i, c in enumerate(comps):
        v = builder.insert_value(v, c, i)
    return v


def _comps(context, builder, ty, val):
    """The float32 components of a constructor argument (GLSL 5.4.1 conversions)."""
    if _is_val(ty):
        return [builder.extract_value(val, i) for i in range(ty.size)]
    if isinstance(ty, BVecType):                      # true -> 1.0, false -> 0.0
        return [builder.uitofp(builder.extract_value(val, i), _FLT) for i in range(ty.size)]
    if isinstance(ty, IntVecType):                    # the held value: signed for both (uvec's are >= 0)
        return [builder.sitofp(builder.extract_value(val, i), _FLT) for i in range(ty.size)]
    return [context.cast(builder, val, ty, types.float32)]


def _scalars(builder, ty, val):
    """(Numba type, LLVM value) of each component of a constructor argument."""
    if type(ty) in COMPONENT:
        return [(COMPONENT[type(ty)], builder.extract_value(val, i)) for i in range(ty.size)]
    return [(ty, val)]


_FLT = ir.FloatType()


@lower_constant(VecType)
@lower_constant(MatType)
@lower_constant(IntVecType)
def _lower_constant(context, builder, ty, value):
    """A vector or matrix the shader reads from its module (`TINT = vec3(0.9, 0.6, 0.3)`): a constant."""
    return _pack(context, builder, ty, [context.get_constant(COMPONENT[type(ty)], c) for c in value._c])

# --- constructors ---


def _nbdesc(t):
    if isinstance(t, (VecType, BVecType, IntVecType)):
        return ("v", t.n)
    if isinstance(t, MatType):
        return ("m", t.size)
    if _is_num(t):
        return ("s", 1)
    return None


def _type_constructor(pycls, n, is_mat, rt):
    """The typing of a vector or matrix constructor call: GLSL 5.4.2's rules, as the Python class checks them."""
    class CtorTemplate(AbstractTemplate):
        key = pycls

        def generic(self, args, kws):
            if kws:
                return None
            descs = [_nbdesc(a) for a in args]
            if any(d is None for d in descs):
                raise TypingError(f"{pycls.glsl_name}({', '.join(map(_tname, args))}): "
                                  f"unsupported argument type")
            try:
                _ctor_plan(pycls.glsl_name, n, is_mat, descs)
            except TypeError as e:
                raise TypingError(str(e))
            return signature(rt, *args)

    infer_global(pycls, types.Function(CtorTemplate))


def _make_ctor_template(pycls, is_mat):
    n = pycls.dim if is_mat else pycls.size
    rt = MAT_T[n] if is_mat else VEC_T[n]
    _type_constructor(pycls, n, is_mat, rt)

    @lower_builtin(pycls, types.VarArg(types.Any))
    def _lower_ctor(context, builder, sig, args):
        descs = [_nbdesc(a) for a in sig.args]
        plan = _ctor_plan(pycls.glsl_name, n, is_mat, descs)
        if plan == "broadcast":
            s = _comps(context, builder, sig.args[0], args[0])[0]
            return _pack(context, builder, rt, [s] * n)
        if plan == "diag":
            s = _comps(context, builder, sig.args[0], args[0])[0]
            z = ir.Constant(_FLT, 0.0)
            return _pack(context, builder, rt,
                         [s if i == j else z for j in range(n) for i in range(n)])
        if plan == "resize":
            src = _comps(context, builder, sig.args[0], args[0])
            k = sig.args[0].n
            one, z = ir.Constant(_FLT, 1.0), ir.Constant(_FLT, 0.0)
            out = []
            for j in range(n):
                for i in range(n):
                    out.append(src[j * k + i] if (i < k and j < k) else (one if i == j else z))
            return _pack(context, builder, rt, out)
        comps = []
        for t, a in zip(sig.args, args):
            comps.extend(_comps(context, builder, t, a))
        return _pack(context, builder, rt, comps[:rt.size])


for _cls in (vec2, vec3, vec4):
    _make_ctor_template(_cls, False)
for _cls in (mat2, mat3, mat4):
    _make_ctor_template(_cls, True)

# --- swizzles: one generic attribute resolver per vector family ---


def _register_swizzles(vector_type, component_type, family):
    """v.x / v.zyx on a vector type: a component, or a vector of the same family (`family`, or the family
    `family(type)` gives)."""
    def family_of(typ):
        return family(typ) if callable(family) else family

    class _Swizzles(AttributeTemplate):
        key = vector_type

        def generic_resolve(self, typ, attr):
            idx = _swizzle(attr, typ.n)
            if idx is None:
                return None
            return component_type if len(idx) == 1 else family_of(typ)[len(idx)]

    infer_getattr(_Swizzles)

    @lower_getattr_generic(vector_type)
    def _lower_swizzle(context, builder, typ, val, attr):
        idx = _swizzle(attr, typ.n)
        if len(idx) == 1:
            return builder.extract_value(val, idx[0])
        return _pack(context, builder, family_of(typ)[len(idx)], [builder.extract_value(val, i) for i in idx])


_register_swizzles(VecType, types.float32, VEC_T)

# --- indexing ---


@infer_global(operator.getitem)
class _GetItem(AbstractTemplate):
    key = operator.getitem

    def generic(self, args, kws):
        if len(args) != 2:
            return None
        a, i = args
        if not (_is_val(a) or isinstance(a, (BVecType, IntVecType))):
            return None
        if not isinstance(i, types.Integer):
            raise TypingError(f"{a.name}[{i}]: index must be an integer")
        rt = types.boolean if isinstance(a, BVecType) else types.float32 if isinstance(a, VecType) else \
            types.int64 if isinstance(a, IntVecType) else VEC_T[a.n]
        return signature(rt, a, i)


def _dyn_index(context, builder, elems, elty, idx, idxty):
    """elems[idx] for a dynamic integer index via a stack array (SROA'd away)."""
    n = len(elems)
    arrty = ir.ArrayType(elty, n)
    arr = ir.Constant(arrty, ir.Undefined)
    for k, e in enumerate(elems):
        arr = builder.insert_value(arr, e, k)
    slot = cgutils.alloca_once(builder, arrty)
    builder.store(arr, slot)
    idx = context.cast(builder, idx, idxty, types.intp)
    ptr = builder.gep(slot, [ir.Constant(ir.IntType(32), 0), idx])
    return builder.load(ptr)


def _register_component_index(vector_type, element):
    """v[i] of a vector type whose components are LLVM values of type `element`."""
    @lower_builtin(operator.getitem, vector_type, types.Integer)
    def _lower(context, builder, sig, args):
        vt, it = sig.args
        elements = [builder.extract_value(args[0], k) for k in range(vt.n)]
        if isinstance(args[1], ir.Constant):
            return elements[args[1].constant]
        return _dyn_index(context, builder, elements, element, args[1], it)


_register_component_index(VecType, _FLT)


@lower_builtin(operator.getitem, MatType, types.Integer)
def _lower_mat_getitem(context, builder, sig, args):
    mt, it = sig.args
    n = mt.n
    cols = []
    for j in range(n):
        cols.append(_pack(context, builder, VEC_T[n],
                          [builder.extract_value(args[0], j * n + i) for i in range(n)]))
    if isinstance(args[1], ir.Constant):
        return cols[args[1].constant]
    return _dyn_index(context, builder, cols, context.get_value_type(VEC_T[n]), args[1], it)

# --- arithmetic operators ---


_OPSYM = {operator.add: "+", operator.sub: "-", operator.mul: "*", operator.truediv: "/",
          operator.iadd: "+", operator.isub: "-", operator.imul: "*", operator.itruediv: "/"}
_OPBASE = {operator.iadd: operator.add, operator.isub: operator.sub,
           operator.imul: operator.mul, operator.itruediv: operator.truediv}
_IROP = {operator.add: "fadd", operator.sub: "fsub", operator.mul: "fmul",
         operator.truediv: "fdiv"}


def _binop_type(op, a, b):
    """Result type of a op b, None if not ours; raises TypingError on misuse."""
    if not (_is_val(a) or _is_val(b)):
        return None
    base = _OPBASE.get(op, op)
    sym = _OPSYM[op]
    what = f"{_tname(a)} {sym} {_tname(b)}"
    def same_size(result):
        if a.n != b.n:
            raise TypingError(f"{what}: sizes differ")
        return result

    if type(a) is type(b) and isinstance(a, (VecType, MatType)):
        return same_size(a)
    if _is_val(a) and _is_num(b):
        return a
    if _is_num(a) and _is_val(b):
        return b
    if base is operator.mul:
        if isinstance(a, MatType) and isinstance(b, VecType):
            return same_size(b)
        if isinstance(a, VecType) and isinstance(b, MatType):
            return same_size(a)
    raise TypingError(f"{what}: operation not defined")


def _emit(builder, irop, x, y):
    return getattr(builder, irop)(x, y)


def _lower_matvec(builder, mc, vc, n):
    out = []
    for i in range(n):
        acc = builder.fmul(mc[i], vc[0])
        for j in range(1, n):
            acc = builder.fadd(acc, builder.fmul(mc[j * n + i], vc[j]))
        out.append(acc)
    return out


def _lower_vecmat(builder, vc, mc, n):
    out = []
    for j in range(n):
        acc = builder.fmul(vc[n - 1], mc[j * n + n - 1])
        for i in range(n - 2, -1, -1):
            acc = builder.fadd(acc, builder.fmul(vc[i], mc[j * n + i]))
        out.append(acc)
    return out


def _make_binop(op):
    base = _OPBASE.get(op, op)
    irop = _IROP[base]

    class BinTemplate(AbstractTemplate):
        key = op

        def generic(self, args, kws):
            if len(args) != 2 or kws:
                return None
            a, b = args
            rt = _binop_type(op, a, b)
            if rt is None:
                return None
            return signature(rt, a, b)

    infer_global(op)(BinTemplate)

    def lower(context, builder, sig, args):
        a, b = sig.args
        rt = sig.return_type
        if base is operator.mul:
            if isinstance(a, MatType) and isinstance(b, VecType):
                return _pack(context, builder, rt, _lower_matvec(
                    builder, _comps(context, builder, a, args[0]),
                    _comps(context, builder, b, args[1]), a.n))
            if isinstance(a, VecType) and isinstance(b, MatType):
                return _pack(context, builder, rt, _lower_vecmat(
                    builder, _comps(context, builder, a, args[0]),
                    _comps(context, builder, b, args[1]), b.n))
            if isinstance(a, MatType) and isinstance(b, MatType):
                n = a.n
                ac = _comps(context, builder, a, args[0])
                bc = _comps(context, builder, b, args[1])
                out = []
                for j in range(n):
                    out.extend(_lower_matvec(builder, ac, bc[j * n:(j + 1) * n], n))
                return _pack(context, builder, rt, out)
        ac = _comps(context, builder, a, args[0])
        bc = _comps(context, builder, b, args[1])
        if len(ac) == 1:
            ac = ac * rt.size
        if len(bc) == 1:
            bc = bc * rt.size
        return _pack(context, builder, rt, [_emit(builder, irop, x, y) for x, y in zip(ac, bc)])

    for ta, tb in ((VecType, VecType), (VecType, types.Number), (types.Number, VecType),
                   (MatType, MatType), (MatType, types.Number), (types.Number, MatType),
                   (MatType, VecType), (VecType, MatType),
                   (VecType, types.Boolean), (types.Boolean, VecType)):
        lower_builtin(op, ta, tb)(lower)


for _op in (operator.add, operator.sub, operator.mul, operator.truediv,
            operator.iadd, operator.isub, operator.imul, operator.itruediv):
    _make_binop(_op)


def _make_unary(op):
    class UnTemplate(AbstractTemplate):
        key = op

        def generic(self, args, kws):
            if len(args) == 1 and _is_val(args[0]):
                return signature(args[0], args[0])

    infer_global(op)(UnTemplate)

    def lower(context, builder, sig, args):
        t = sig.args[0]
        if op is operator.pos:
            return args[0]
        return _pack(context, builder, t,
                     [builder.fneg(c) for c in _comps(context, builder, t, args[0])])

    lower_builtin(op, VecType)(lower)
    lower_builtin(op, MatType)(lower)


_make_unary(operator.neg)
_make_unary(operator.pos)


def _scalar_arg_check(name, *tys):
    for t in tys:
        if not _is_num(t):
            raise TypingError(f"{name}({', '.join(map(_tname, tys))}): expects float scalars")


# --- bvec2-4: constructors, swizzles, indexing (no arithmetic) ---

def _truth(context, builder, ty, value):
    """The i1 truth values of a constructor argument: bools as they are, numbers != 0 (NaN is true)."""
    if isinstance(ty, BVecType):
        return [builder.extract_value(value, i) for i in range(ty.n)]
    if isinstance(ty, IntVecType):
        return [builder.icmp_unsigned("!=", builder.extract_value(value, i), ir.Constant(ir.IntType(64), 0))
                for i in range(ty.n)]
    if isinstance(ty, VecType):
        return [builder.fcmp_unordered("!=", builder.extract_value(value, i), ir.Constant(_FLT, 0.0))
                for i in range(ty.n)]
    if isinstance(ty, types.Boolean):
        return [value]
    if isinstance(ty, types.Float):
        return [builder.fcmp_unordered("!=", value, ir.Constant(value.type, 0.0))]
    return [builder.icmp_unsigned("!=", value, ir.Constant(value.type, 0))]


def _make_bvec_ctor(n):
    pycls, rt = _BVECS[n], BVEC_T[n]
    _type_constructor(pycls, n, False, rt)

    @lower_builtin(pycls, types.VarArg(types.Any))
    def _lower(context, builder, sig, args):
        truths = []
        for t, a in zip(sig.args, args):
            truths.extend(_truth(context, builder, t, a))
        if len(truths) == 1:
            truths = truths * n
        return _pack(context, builder, rt, truths[:n])


for _n in (2, 3, 4):
    _make_bvec_ctor(_n)


_register_swizzles(BVecType, types.boolean, BVEC_T)


_register_component_index(BVecType, ir.IntType(1))


# --- ivec2-4 and uvec2-4: constructors, swizzles, indexing, GLSL's integer operators ---

def _convert(context, builder, source_type, value, component):
    """One component converted to int or uint (GLSL 5.4.1), by the functions the Python classes use."""
    if isinstance(source_type, types.Boolean):
        return builder.zext(value, ir.IntType(64))
    if isinstance(source_type, types.Float):
        function = integer.int_of_float if component == "int" else integer.uint_of_float
        return context.compile_internal(builder, function, signature(types.int64, types.float32),
                                        [context.cast(builder, value, source_type, types.float32)])
    function = integer.int_wrap if component == "int" else integer.uint_wrap
    return context.compile_internal(builder, function, signature(types.int64, types.int64),
                                    [context.cast(builder, value, source_type, types.int64)])


class _UintConversion(AbstractTemplate):
    """uint(x) of a scalar: a 64-bit int holding the uint (the shader compiler calls the same functions)."""
    key = uint

    def generic(self, args, kws):
        if len(args) == 1 and not kws and isinstance(args[0], (types.Number, types.Boolean)):
            return signature(types.int64, args[0])


infer_global(uint, types.Function(_UintConversion))


@lower_builtin(uint, types.Any)
def _lower_uint(context, builder, sig, args):
    return _convert(context, builder, sig.args[0], args[0], "uint")


def _make_int_vector_constructor(rt):
    _type_constructor(rt.pycls, rt.n, False, rt)

    @lower_builtin(rt.pycls, types.VarArg(types.Any))
    def _lower(context, builder, sig, args):
        scalars = [pair for t, a in zip(sig.args, args) for pair in _scalars(builder, t, a)]
        components = [_convert(context, builder, t, v, rt.component) for t, v in scalars[:rt.n]]
        return _pack(context, builder, rt, components * rt.n if len(components) == 1 else components)


for _n in (2, 3, 4):
    _make_int_vector_constructor(IVEC_T[_n])
    _make_int_vector_constructor(UVEC_T[_n])

_register_swizzles(IntVecType, types.int64, lambda t: IVEC_T if t.signed else UVEC_T)


_register_component_index(IntVecType, ir.IntType(64))


_INTEGER_OPERATORS = {operator.add: "+", operator.sub: "-", operator.mul: "*", operator.floordiv: "//",
                      operator.mod: "%", operator.lshift: "<<", operator.rshift: ">>", operator.and_: "&",
                      operator.or_: "|", operator.xor: "^", operator.iadd: "+", operator.isub: "-",
                      operator.imul: "*", operator.ifloordiv: "//", operator.imod: "%", operator.ilshift: "<<",
                      operator.irshift: ">>", operator.iand: "&", operator.ior: "|", operator.ixor: "^"}


def _int_vector_result(symbol, a, b):
    """The type of `a symbol b` with an integer vector operand, None if neither is one; raises on misuse."""
    if not (isinstance(a, IntVecType) or isinstance(b, IntVecType)):
        return None
    if isinstance(a, IntVecType) and isinstance(b, IntVecType):
        if a.n == b.n and (a == b or symbol in ("<<", ">>")):
            return a
    elif isinstance(a, IntVecType) and isinstance(b, types.Integer):
        return a
    elif isinstance(b, IntVecType) and isinstance(a, types.Integer):
        return b
    raise TypingError(f"{_tname(a)} {symbol} {_tname(b)}: not defined")


def _make_int_vector_operator(op, symbol):
    class Template(AbstractTemplate):
        key = op

        def generic(self, args, kws):
            if len(args) == 2 and not kws:
                result = _int_vector_result(symbol, *args)
                if result is not None:
                    return signature(result, *args)

    infer_global(op)(Template)

    def lower(context, builder, sig, args):
        result = sig.return_type
        function = (_SIGNED_OPERATORS if result.signed else _UNSIGNED_OPERATORS)[symbol]
        operands = []
        for t, a in zip(sig.args, args):
            operands.append([builder.extract_value(a, i) for i in range(t.n)] if isinstance(t, IntVecType)
                            else [context.cast(builder, a, t, types.int64)] * result.n)
        scalar = signature(types.int64, types.int64, types.int64)
        return _pack(context, builder, result, [context.compile_internal(builder, function, scalar, [x, y])
                                                for x, y in zip(*operands)])

    for pair in ((IntVecType, IntVecType), (IntVecType, types.Integer), (types.Integer, IntVecType)):
        lower_builtin(op, *pair)(lower)


for _op, _symbol in _INTEGER_OPERATORS.items():
    _make_int_vector_operator(_op, _symbol)


def _make_int_vector_unary(op):
    class Template(AbstractTemplate):
        key = op

        def generic(self, args, kws):
            if len(args) == 1 and isinstance(args[0], IntVecType):
                return signature(args[0], args[0])

    infer_global(op)(Template)

    @lower_builtin(op, IntVecType)
    def lower(context, builder, sig, args):
        t = sig.args[0]
        components = [builder.extract_value(args[0], i) for i in range(t.n)]
        if op is operator.pos:
            return args[0]
        if op is operator.invert:
            mask = ir.Constant(ir.IntType(64), -1 if t.signed else 0xFFFFFFFF)
            return _pack(context, builder, t, [builder.xor(c, mask) for c in components])
        subtract = (_SIGNED_OPERATORS if t.signed else _UNSIGNED_OPERATORS)["-"]
        scalar = signature(types.int64, types.int64, types.int64)
        zero = ir.Constant(ir.IntType(64), 0)
        return _pack(context, builder, t, [context.compile_internal(builder, subtract, scalar, [zero, c])
                                           for c in components])


for _op in (operator.neg, operator.pos, operator.invert):
    _make_int_vector_unary(_op)

"""GLSL-like shader dialect: value types (vec2-4, mat2-4) and built-ins.

Every name here works in two modes with bit-identical float32 results:

* plain Python (debug mode): small ``__slots__`` classes holding numpy float32
  components; every operation rounds to float32 exactly like the compiled code;
* Numba nopython mode: the same classes are Numba value types (structs of
  float32 kept in registers), operators are lowered straight to LLVM IR, and
  built-ins are ``overload``\\ s whose implementations are the very same
  dialect functions the Python mode runs (so operation order cannot diverge).

Arithmetic facts measured against Mesa 22.3 llvmpipe are in
notes/glsl-arithmetic.md; the implementations below follow them.
"""
import math
import operator
import ctypes
import ctypes.util

import numpy as np
import numba
from numba.core import types, cgutils
from numba.core.errors import TypingError
from numba.core.typing.templates import (AbstractTemplate, AttributeTemplate,
                                         signature, infer_global, infer_getattr)
from numba.core.imputils import lower_builtin, lower_getattr_generic
from numba.extending import (models, register_model, typeof_impl, overload, register_jitable,
                             intrinsic, unbox, box, NativeValue)
from llvmlite import ir

float32 = np.float32
_F32 = np.float32

__all__ = [
    "vec2", "vec3", "vec4", "mat2", "mat3", "mat4", "float32", "fma",
    "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan",
    "pow", "exp", "log", "exp2", "log2", "sqrt", "inversesqrt",
    "abs", "sign", "floor", "ceil", "trunc", "round", "roundEven", "fract",
    "mod", "min", "max", "clamp", "mix", "step", "smoothstep",
    "length", "distance", "dot", "cross", "normalize", "faceforward",
    "reflect", "refract", "transpose", "determinant", "inverse",
    "matrixCompMult",
    "load_float", "load_int", "load_vec2", "load_vec3", "load_vec4",
    "load_mat2", "load_mat3", "load_mat4",
    "store_float", "store_int", "store_vec2", "store_vec3", "store_vec4",
    "store_mat2", "store_mat3", "store_mat4",
    "LOADERS", "STORERS", "TYPES", "type_name",
]

_PYABS, _PYMIN, _PYMAX, _PYROUND = abs, min, max, round   # keep Python's

# ---------------------------------------------------------------------------
# Swizzles (shared by both modes)
# ---------------------------------------------------------------------------
_SWZ_SETS = ("xyzw", "rgba", "stpq")
_swz_cache = {}


def _swizzle(name, n):
    """Tuple of component indices for swizzle *name* on a vecN, or None."""
    key = (name, n)
    r = _swz_cache.get(key, False)
    if r is not False:
        return r
    r = None
    if 1 <= len(name) <= 4:
        for s in _SWZ_SETS:
            if all(ch in s for ch in name):
                idx = tuple(s.index(ch) for ch in name)
                if _PYMAX(idx) < n:
                    r = idx
                break
    _swz_cache[key] = r
    return r


# ---------------------------------------------------------------------------
# Python mode: value classes
# ---------------------------------------------------------------------------
def _f32(x):
    if type(x) is _F32:
        return x
    return _F32(x)


def _is_scalar(x):
    return isinstance(x, (int, float, np.floating, np.integer, bool, np.bool_))


class _Value:
    __slots__ = ("_c",)
    __array_ufunc__ = None        # numpy scalars defer to our reflected ops
    size = 0
    glsl_name = ""

    @classmethod
    def _make(cls, comps):
        o = object.__new__(cls)
        o._c = tuple(comps)
        return o

    def __eq__(self, other):
        return type(self) is type(other) and self._c == other._c

    def __ne__(self, other):
        return not self.__eq__(other)

    __hash__ = None

    def __reduce__(self):
        return (type(self), tuple(float(c) for c in self._c))

    def __pos__(self):
        return self

    def __neg__(self):
        return self._make(-c for c in self._c)

    def to_numpy(self):
        return np.array(self._c, dtype=np.float32)


def _ctor_plan(name, n, is_mat, descs):
    """Check a constructor call; *descs* is a list of ('s',1)/('v',k)/('m',k).

    Returns 'broadcast', 'diag', 'resize' or 'concat'; raises TypeError."""
    if not descs:
        raise TypeError(f"{name}(): constructor needs arguments")
    if len(descs) == 1:
        kind, k = descs[0]
        if kind == "s":
            return "diag" if is_mat else "broadcast"
        if is_mat and kind == "m":
            return "resize"
        if not is_mat and kind == "v" and k >= n:
            return "concat"          # truncation vec3(v4)
        if kind == "m" and not is_mat:
            raise TypeError(f"{name}({_descname(descs[0])}): cannot build a vector from a matrix")
    if any(kind == "m" for kind, _ in descs):
        raise TypeError(f"{name}({', '.join(map(_descname, descs))}): matrix arguments "
                        f"only allowed alone")
    need = n * n if is_mat else n
    total = sum(k for _, k in descs)
    lastk = descs[-1][1]
    if total < need or total - lastk >= need:
        raise TypeError(f"{name}({', '.join(map(_descname, descs))}): got {total} components,"
                        f" {name} needs {need}")
    return "concat"


def _descname(d):
    kind, k = d
    return "float" if kind == "s" else (f"vec{k}" if kind == "v" else f"mat{int(math.isqrt(k))}")


def _pydesc(a):
    if isinstance(a, _Vec):
        return ("v", a.size)
    if isinstance(a, _Mat):
        return ("m", a.size)
    if _is_scalar(a):
        return ("s", 1)
    raise TypeError(f"unsupported constructor argument of type {type(a).__name__}")


def _resize_mat(src_c, k, n):
    """Column-major k x k -> n x n: upper-left block, identity elsewhere."""
    out = []
    for j in range(n):
        for i in range(n):
            if i < k and j < k:
                out.append(src_c[j * k + i])
            else:
                out.append(_F32(1.0) if i == j else _F32(0.0))
    return out


class _Vec(_Value):
    __slots__ = ()

    def __init__(self, *args):
        n = self.size
        plan = _ctor_plan(self.glsl_name, n, False, [_pydesc(a) for a in args])
        if plan == "broadcast":
            self._c = (_f32(args[0]),) * n
            return
        comps = []
        for a in args:
            if isinstance(a, _Value):
                comps.extend(a._c)
            else:
                comps.append(_f32(a))
        self._c = tuple(comps[:n])

    def __getattr__(self, name):
        idx = _swizzle(name, self.size)
        if idx is None:
            raise AttributeError(f"{self.glsl_name} has no component or swizzle {name!r}")
        c = self._c
        if len(idx) == 1:
            return c[idx[0]]
        return _VECS[len(idx)]._make(c[i] for i in idx)

    def __setattr__(self, name, value):
        if name == "_c":
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"{self.glsl_name} is immutable (cannot set .{name})")

    def __getitem__(self, i):
        return self._c[operator.index(i)]

    def __len__(self):
        return self.size

    def __iter__(self):
        return iter(self._c)

    def __repr__(self):
        return f"{self.glsl_name}({', '.join(repr(float(c)) for c in self._c)})"

    def _bin(self, other, op, sym, reflected=False):
        if isinstance(other, _Vec):
            if other.size != self.size:
                a, b = (other, self) if reflected else (self, other)
                raise TypeError(f"{a.glsl_name} {sym} {b.glsl_name}: sizes differ")
            if reflected:
                return self._make(op(y, x) for x, y in zip(self._c, other._c))
            return self._make(op(x, y) for x, y in zip(self._c, other._c))
        if _is_scalar(other):
            s = _f32(other)
            if reflected:
                return self._make(op(s, x) for x in self._c)
            return self._make(op(x, s) for x in self._c)
        return NotImplemented

    def __add__(self, o): return self._bin(o, operator.add, "+")
    def __radd__(self, o): return self._bin(o, operator.add, "+", True)
    def __sub__(self, o): return self._bin(o, operator.sub, "-")
    def __rsub__(self, o): return self._bin(o, operator.sub, "-", True)

    def __mul__(self, o):
        if isinstance(o, _Mat):
            return _py_vecmat(self, o)
        return self._bin(o, operator.mul, "*")

    def __rmul__(self, o): return self._bin(o, operator.mul, "*", True)
    def __truediv__(self, o): return self._bin(o, _pydiv, "/")
    def __rtruediv__(self, o): return self._bin(o, _pydiv, "/", True)


def _pydiv(a, b):
    with np.errstate(all="ignore"):
        return a / b


class _Mat(_Value):
    __slots__ = ()
    dim = 0

    def __init__(self, *args):
        n = self.dim
        plan = _ctor_plan(self.glsl_name, n, True, [_pydesc(a) for a in args])
        if plan == "diag":
            s = _f32(args[0])
            z = _F32(0.0)
            self._c = tuple(s if i == j else z for j in range(n) for i in range(n))
            return
        if plan == "resize":
            a = args[0]
            self._c = tuple(_resize_mat(a._c, a.dim, n))
            return
        comps = []
        for a in args:
            if isinstance(a, _Value):
                comps.extend(a._c)
            else:
                comps.append(_f32(a))
        self._c = tuple(comps[:n * n])

    def __setattr__(self, name, value):
        if name == "_c":
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"{self.glsl_name} is immutable")

    def __getitem__(self, i):
        i = operator.index(i)
        n = self.dim
        if not 0 <= i < n:
            raise IndexError(f"{self.glsl_name} column index {i} out of range")
        return _VECS[n]._make(self._c[i * n:(i + 1) * n])

    def __len__(self):
        return self.dim

    def __iter__(self):
        return (self[i] for i in range(self.dim))

    def __repr__(self):
        cols = ", ".join("(" + ", ".join(repr(float(c)) for c in col._c) + ")" for col in self)
        return f"{self.glsl_name}({cols})"

    def _cw(self, other, op, sym, reflected=False):
        if isinstance(other, _Mat):
            if other.dim != self.dim:
                a, b = (other, self) if reflected else (self, other)
                raise TypeError(f"{a.glsl_name} {sym} {b.glsl_name}: sizes differ")
            return self._make(op(x, y) for x, y in zip(self._c, other._c))
        if _is_scalar(other):
            s = _f32(other)
            if reflected:
                return self._make(op(s, x) for x in self._c)
            return self._make(op(x, s) for x in self._c)
        if isinstance(other, _Vec):
            a, b = (other, self) if reflected else (self, other)
            raise TypeError(f"{a.glsl_name} {sym} {b.glsl_name}: not defined")
        return NotImplemented

    def __add__(self, o): return self._cw(o, operator.add, "+")
    def __radd__(self, o): return self._cw(o, operator.add, "+", True)
    def __sub__(self, o): return self._cw(o, operator.sub, "-")
    def __rsub__(self, o): return self._cw(o, operator.sub, "-", True)
    def __truediv__(self, o): return self._cw(o, _pydiv, "/")
    def __rtruediv__(self, o): return self._cw(o, _pydiv, "/", True)

    def __mul__(self, o):
        if isinstance(o, _Vec):
            if o.size != self.dim:
                raise TypeError(f"{self.glsl_name} * {o.glsl_name}: sizes differ")
            return _py_matvec(self, o)
        if isinstance(o, _Mat):
            if o.dim != self.dim:
                raise TypeError(f"{self.glsl_name} * {o.glsl_name}: sizes differ")
            n = self.dim
            comps = []
            for j in range(n):
                comps.extend(_py_matvec(self, o[j])._c)
            return self._make(comps)
        return self._cw(o, operator.mul, "*")

    def __rmul__(self, o): return self._cw(o, operator.mul, "*", True)


def _py_matvec(m, v):
    # r_i = ((m0i*v0 + m1i*v1) + m2i*v2) + m3i*v3
    n = m.dim
    c = m._c
    vc = v._c
    out = []
    for i in range(n):
        acc = c[i] * vc[0]
        for j in range(1, n):
            acc = acc + c[j * n + i] * vc[j]
        out.append(acc)
    return _VECS[n]._make(out)


def _py_vecmat(v, m):
    n = m.dim
    if v.size != n:
        raise TypeError(f"{v.glsl_name} * {m.glsl_name}: sizes differ")
    c = m._c
    vc = v._c
    out = []
    for j in range(n):          # r_j = dot(v, column j), summed last to first
        acc = vc[n - 1] * c[j * n + n - 1]
        for i in range(n - 2, -1, -1):
            acc = acc + vc[i] * c[j * n + i]
        out.append(acc)
    return _VECS[n]._make(out)


class vec2(_Vec):
    __slots__ = ()
    size = 2
    glsl_name = "vec2"


class vec3(_Vec):
    __slots__ = ()
    size = 3
    glsl_name = "vec3"


class vec4(_Vec):
    __slots__ = ()
    size = 4
    glsl_name = "vec4"


class mat2(_Mat):
    __slots__ = ()
    size = 4
    dim = 2
    glsl_name = "mat2"


class mat3(_Mat):
    __slots__ = ()
    size = 9
    dim = 3
    glsl_name = "mat3"


class mat4(_Mat):
    __slots__ = ()
    size = 16
    dim = 4
    glsl_name = "mat4"


_VECS = {2: vec2, 3: vec3, 4: vec4}
_MATS = {2: mat2, 3: mat3, 4: mat4}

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


class _F32Struct(models.StructModel):
    def __init__(self, dmm, fe_type):
        members = [(f"c{i}", types.float32) for i in range(fe_type.size)]
        super().__init__(dmm, fe_type, members)


register_model(VecType)(_F32Struct)
register_model(MatType)(_F32Struct)

VEC_T = {n: VecType(n) for n in (2, 3, 4)}
MAT_T = {n: MatType(n) for n in (2, 3, 4)}
for _n in (2, 3, 4):
    _VECS[_n]._nbtype = VEC_T[_n]
    _MATS[_n]._nbtype = MAT_T[_n]


@typeof_impl.register(_Value)
def _typeof_value(val, c):
    return type(val)._nbtype


def _is_val(t):
    return isinstance(t, (VecType, MatType))


def _is_num(t):
    return isinstance(t, (types.Number, types.Boolean))


def _tname(t):
    if isinstance(t, (VecType, MatType)):
        return t.name
    if isinstance(t, types.Float):
        return "float" if t == types.float32 else str(t)
    return str(t)


# --- boxing / unboxing (so tests and uniforms can pass values in and out) ---

def _make_unbox(nbt):
    @unbox(type(nbt))
    def _unbox(typ, obj, c):
        tupty = types.UniTuple(types.float32, typ.size)
        tobj = c.pyapi.object_getattr_string(obj, "_c")
        native = c.unbox(tupty, tobj)
        c.pyapi.decref(tobj)
        arr = native.value
        val = _pack(c.context, c.builder, typ,
                    [c.builder.extract_value(arr, i) for i in range(typ.size)])
        return NativeValue(val, is_error=native.is_error)

    @box(type(nbt))
    def _box(typ, val, c):
        tupty = types.UniTuple(types.float32, typ.size)
        tup = c.context.make_tuple(c.builder, tupty,
                                   [c.builder.extract_value(val, i) for i in range(typ.size)])
        tobj = c.box(tupty, tup)
        clsobj = c.pyapi.unserialize(c.pyapi.serialize_object(typ.pycls))
        res = c.pyapi.call(clsobj, tobj)
        c.pyapi.decref(tobj)
        c.pyapi.decref(clsobj)
        return res


_make_unbox(VEC_T[2])
_make_unbox(MAT_T[2])

# ---------------------------------------------------------------------------
# Numba lowering helpers
# ---------------------------------------------------------------------------


def _pack(context, builder, ty, comps):
    v = ir.Constant(context.get_value_type(ty), ir.Undefined)
    for i, c in enumerate(comps):
        v = builder.insert_value(v, c, i)
    return v


def _comps(context, builder, ty, val):
    if _is_val(ty):
        return [builder.extract_value(val, i) for i in range(ty.size)]
    return [context.cast(builder, val, ty, types.float32)]


_FLT = ir.FloatType()

# --- constructors ---


def _nbdesc(t):
    if isinstance(t, VecType):
        return ("v", t.n)
    if isinstance(t, MatType):
        return ("m", t.size)
    if _is_num(t):
        return ("s", 1)
    return None


def _make_ctor_template(pycls, is_mat):
    n = pycls.dim if is_mat else pycls.size
    rt = MAT_T[n] if is_mat else VEC_T[n]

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

# --- swizzles: one generic attribute resolver ---


@infer_getattr
class _VecAttrs(AttributeTemplate):
    key = VecType

    def generic_resolve(self, typ, attr):
        idx = _swizzle(attr, typ.n)
        if idx is None:
            return None
        return types.float32 if len(idx) == 1 else VEC_T[len(idx)]


@lower_getattr_generic(VecType)
def _lower_swizzle(context, builder, typ, val, attr):
    idx = _swizzle(attr, typ.n)
    if len(idx) == 1:
        return builder.extract_value(val, idx[0])
    return _pack(context, builder, VEC_T[len(idx)], [builder.extract_value(val, i) for i in idx])

# --- indexing ---


@infer_global(operator.getitem)
class _GetItem(AbstractTemplate):
    key = operator.getitem

    def generic(self, args, kws):
        if len(args) != 2:
            return None
        a, i = args
        if not _is_val(a):
            return None
        if not isinstance(i, types.Integer):
            raise TypingError(f"{a.name}[{i}]: index must be an integer")
        rt = types.float32 if isinstance(a, VecType) else VEC_T[a.n]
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


@lower_builtin(operator.getitem, VecType, types.Integer)
def _lower_vec_getitem(context, builder, sig, args):
    vt, it = sig.args
    elems = [builder.extract_value(args[0], k) for k in range(vt.n)]
    if isinstance(args[1], ir.Constant):
        return elems[args[1].constant]
    return _dyn_index(context, builder, elems, _FLT, args[1], it)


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
    if isinstance(a, VecType) and isinstance(b, VecType):
        if a.n != b.n:
            raise TypingError(f"{what}: sizes differ")
        return a
    if isinstance(a, MatType) and isinstance(b, MatType):
        if a.n != b.n:
            raise TypingError(f"{what}: sizes differ")
        return a
    if _is_val(a) and _is_num(b):
        return a
    if _is_num(a) and _is_val(b):
        return b
    if base is operator.mul:
        if isinstance(a, MatType) and isinstance(b, VecType):
            if a.n != b.n:
                raise TypingError(f"{what}: sizes differ")
            return b
        if isinstance(a, VecType) and isinstance(b, MatType):
            if a.n != b.n:
                raise TypingError(f"{what}: sizes differ")
            return a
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

# ---------------------------------------------------------------------------
# Scalar float32 primitives (both modes).  Each is a Python function working on
# numpy float32 plus a Numba intrinsic registered for the same object.
# ---------------------------------------------------------------------------


def _scalar_arg_check(name, *tys):
    for t in tys:
        if not _is_num(t):
            raise TypingError(f"{name}({', '.join(map(_tname, tys))}): expects float scalars")


def _llvm_unary(name, llvm_name):
    @intrinsic
    def _intr(typingctx, x):
        _scalar_arg_check(name, x)

        def codegen(context, builder, sig, args):
            v = context.cast(builder, args[0], sig.args[0], types.float32)
            fn = builder.module.declare_intrinsic(llvm_name, [_FLT])
            return builder.call(fn, [v])
        return signature(types.float32, x), codegen
    return _intr


def _floor(x):
    return np.floor(_f32(x))


def _ceil(x):
    return np.ceil(_f32(x))


def _trunc(x):
    return np.trunc(_f32(x))


def _rint(x):
    return np.rint(_f32(x))


def _fabs(x):
    return np.abs(_f32(x))


def _sqrt(x):
    with np.errstate(all="ignore"):
        return np.sqrt(_f32(x))


def _fdiv(a, b):
    with np.errstate(all="ignore"):
        return _f32(a) / _f32(b)


def _register_unary(pf, ii):
    def ov(x):
        return lambda x: ii(x)
    overload(pf, inline="always")(ov)


for _pf, _ln in ((_floor, "llvm.floor"), (_ceil, "llvm.ceil"), (_trunc, "llvm.trunc"),
                 (_rint, "llvm.rint"), (_fabs, "llvm.fabs"), (_sqrt, "llvm.sqrt")):
    _register_unary(_pf, _llvm_unary(_pf.__name__, _ln))


@intrinsic
def _fdiv_intr(typingctx, a, b):
    _scalar_arg_check("/", a, b)

    def codegen(context, builder, sig, args):
        x = context.cast(builder, args[0], sig.args[0], types.float32)
        y = context.cast(builder, args[1], sig.args[1], types.float32)
        return builder.fdiv(x, y)
    return signature(types.float32, a, b), codegen


overload(_fdiv, inline="always")(lambda a, b: (lambda a, b: _fdiv_intr(a, b)))

# --- bit casts (for ported polynomial code) ---


def _bits(x):
    """float32 -> int32 bit pattern (as np.int32)."""
    return np.array(_f32(x), dtype=np.float32).view(np.int32)[()]


def _from_bits(i):
    return np.array(i, dtype=np.int64).astype(np.int32).view(np.float32)[()]


@intrinsic
def _bits_intr(typingctx, x):
    def codegen(context, builder, sig, args):
        v = context.cast(builder, args[0], sig.args[0], types.float32)
        return builder.bitcast(v, ir.IntType(32))
    return signature(types.int32, x), codegen


@intrinsic
def _from_bits_intr(typingctx, i):
    def codegen(context, builder, sig, args):
        v = context.cast(builder, args[0], sig.args[0], types.int32)
        return builder.bitcast(v, _FLT)
    return signature(types.float32, i), codegen


overload(_bits, inline="always")(lambda x: (lambda x: _bits_intr(x)))
overload(_from_bits, inline="always")(lambda i: (lambda i: _from_bits_intr(i)))

# --- fma ---


def _fma_py(a, b, c):
    """Exactly rounded float32 fma: exact float64 product, TwoSum, midpoint fix."""
    a, b, c = float(_f32(a)), float(_f32(b)), float(_f32(c))
    p = a * b                        # exact: 24 x 24 bits
    s = p + c
    if not math.isfinite(s):
        with np.errstate(all="ignore"):
            return _F32(s) if not math.isnan(s) or math.isnan(p + c) else _F32(s)
    bp = s - c
    e = (p - bp) + (c - (s - bp))    # s + e == p + c exactly
    with np.errstate(all="ignore"):
        r = _F32(s)
        if e != 0.0 and float(r) != s:
            # s may sit exactly halfway between two float32s: then the exact
            # value lies on the side given by the sign of e.
            other = np.nextafter(r, _F32(np.inf) if s > float(r) else _F32(-np.inf))
            if float(other) - s == s - float(r):
                s2 = math.nextafter(s, math.inf if e > 0 else -math.inf)
                r = _F32(s2)
    return r


def fused_multiply_add(a, b, c):
    """True fused multiply-add a*b + c with one float32 rounding (componentwise): the pipeline's
    interpolation step (llvmpipe's lp_build_fmuladd on an FMA CPU). Not GLSL's fma(), see below."""
    if isinstance(a, _Vec) or isinstance(b, _Vec) or isinstance(c, _Vec):
        return _py_map(_fma_py, (a, b, c), "fused_multiply_add")
    return _fma_py(a, b, c)


@register_jitable
def fma(a, b, c):
    """GLSL fma() as llvmpipe computes it: NIR lowers it to a multiply and an add, each rounded
    (notes/glsl-arithmetic.md), so shaders match the reference."""
    return a * b + c


@intrinsic
def _fma_intr(typingctx, a, b, c):
    _scalar_arg_check("fma", a, b, c)

    def codegen(context, builder, sig, args):
        vs = [context.cast(builder, v, t, types.float32) for v, t in zip(args, sig.args)]
        fn = builder.module.declare_intrinsic("llvm.fma", [_FLT], ir.FunctionType(_FLT, [_FLT] * 3))
        return builder.call(fn, vs)
    return signature(types.float32, a, b, c), codegen


# ---------------------------------------------------------------------------
# Componentwise built-in machinery
# ---------------------------------------------------------------------------
_COMP = "xyzw"


def _py_map(f, args, name):
    n = None
    for a in args:
        if isinstance(a, _Vec):
            if n is not None and a.size != n:
                raise TypeError(f"{name}({', '.join(_pyname(x) for x in args)}): sizes differ")
            n = a.size
        elif isinstance(a, _Mat):
            raise TypeError(f"{name}: matrix argument not supported")
        elif not _is_scalar(a):
            raise TypeError(f"{name}: unsupported argument type {type(a).__name__}")
    if n is None:
        return f(*[_f32(a) for a in args])
    cols = [a._c if isinstance(a, _Vec) else (_f32(a),) * n for a in args]
    return _VECS[n]._make(f(*xs) for xs in zip(*cols))


def _pyname(x):
    return x.glsl_name if isinstance(x, _Value) else "float"


_gen_cache = {}


def _gen_cw_impl(jf, argtys, name):
    """Generate a Numba impl applying scalar njit function *jf* componentwise."""
    ns = {t.n for t in argtys if isinstance(t, VecType)}
    if any(isinstance(t, MatType) for t in argtys):
        raise TypingError(f"{name}({', '.join(map(_tname, argtys))}): matrix not supported")
    if not all(_is_num(t) or isinstance(t, VecType) for t in argtys):
        return None
    if len(ns) > 1:
        raise TypingError(f"{name}({', '.join(map(_tname, argtys))}): sizes differ")
    kinds = tuple(isinstance(t, VecType) for t in argtys)
    n = ns.pop() if ns else 0
    key = (jf, kinds, n)
    impl = _gen_cache.get(key)
    if impl is not None:
        return impl
    params = [f"a{k}" for k in range(len(argtys))]
    lines = [f"def impl({', '.join(params)}):"]
    for p, isv in zip(params, kinds):
        if not isv:
            lines.append(f"    {p} = float32({p})")
    if n == 0:
        lines.append(f"    return JF({', '.join(params)})")
    else:
        parts = []
        for i in range(n):
            parts.append("JF(" + ", ".join(f"{p}.{_COMP[i]}" if isv else p
                                            for p, isv in zip(params, kinds)) + ")")
        lines.append(f"    return VEC({', '.join(parts)})")
    ns_ = {"JF": jf, "VEC": _VECS.get(n), "float32": np.float32}
    exec("\n".join(lines), ns_)
    impl = ns_["impl"]
    _gen_cache[key] = impl
    return impl


def _dual(f):
    """Register plain-Python dialect function *f* as its own Numba implementation."""
    if getattr(f, "_glsl_dual", False):
        return f
    f._glsl_dual = True
    import inspect
    params = ", ".join(inspect.signature(f).parameters)
    ns = {"f": f}
    exec(f"def ov({params}):\n    return f", ns)
    overload(f)(ns["ov"])
    return f


def _componentwise(name, sfunc, nargs, jfunc=None):
    """Public built-in: Python dispatcher + one Numba overload."""
    jf = jfunc if jfunc is not None else _dual(sfunc)

    if nargs == 1:
        def pyfn(x):
            if isinstance(x, _Vec):
                return x._make(sfunc(c) for c in x._c)
            if isinstance(x, _Mat):
                raise TypeError(f"{name}({x.glsl_name}): matrix not supported")
            return sfunc(_f32(x))

        @overload(pyfn)
        def _ov(a0):
            return _gen_cw_impl(jf, (a0,), name)
    elif nargs == 2:
        def pyfn(x, y):
            return _py_map(sfunc, (x, y), name)

        @overload(pyfn)
        def _ov(a0, a1):
            return _gen_cw_impl(jf, (a0, a1), name)
    else:
        def pyfn(x, y, z):
            return _py_map(sfunc, (x, y, z), name)

        @overload(pyfn)
        def _ov(a0, a1, a2):
            return _gen_cw_impl(jf, (a0, a1, a2), name)
    pyfn.__name__ = pyfn.__qualname__ = name
    pyfn.__doc__ = f"GLSL {name}, componentwise on vectors, float32."
    pyfn._scalar = sfunc
    pyfn._jscalar = jf
    return pyfn


@overload(fused_multiply_add)
def _ov_fma(a0, a1, a2):
    return _gen_cw_impl(_fma_jit, (a0, a1, a2), "fused_multiply_add")


def _fma_s(a, b, c):
    return _fma_intr(a, b, c)


_fma_jit = numba.njit(_fma_s)

# ---------------------------------------------------------------------------
# Scalar implementations (plain Python on float32; njit-compiled unchanged)
# ---------------------------------------------------------------------------
_ZERO = _F32(0.0)
_ONE = _F32(1.0)
_TWO = _F32(2.0)
_THREE = _F32(3.0)
_HALF = _F32(0.5)
_DEG2RAD = _F32(0.017453292519943295)
_RAD2DEG = _F32(57.29577951308232)


def _s_radians(x): return x * _DEG2RAD
def _s_degrees(x): return x * _RAD2DEG
def _s_sqrt(x): return _sqrt(x)
def _s_inversesqrt(x): return _fdiv(_ONE, _sqrt(x))
def _s_abs(x): return _fabs(x)


def _s_sign(x):
    if x > _ZERO:
        return _ONE
    if x < _ZERO:
        return -_ONE
    return x * _ZERO          # keeps 0, -0 -> -0?  (0*0 = 0, -0*0 = -0); NaN stays NaN


def _s_floor(x): return _floor(x)
def _s_ceil(x): return _ceil(x)
def _s_trunc(x): return _trunc(x)
def _s_round(x): return _rint(x)        # Mesa: round() is roundEven
def _s_fract(x): return x - _floor(x)
def _s_mod(x, y): return x - y * _floor(_fdiv(x, y))
def _s_min(x, y): return y if y < x else x
def _s_max(x, y): return y if x < y else x


def _s_clamp(x, lo, hi):
    return _s_min(_s_max(x, lo), hi)


def _s_mix(x, y, a): return x + a * (y - x)        # llvmpipe's lerp (measured)
def _s_step(edge, x): return _ZERO if x < edge else _ONE


def _s_smoothstep(e0, e1, x):
    t = _s_clamp(_fdiv(x - e0, e1 - e0), _ZERO, _ONE)
    return t * (t * (_THREE - _TWO * t))          # Mesa builtin order (measured)


# --- libm float32 (both modes): now only atan(y, x) and the comparison variants use it ---
_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")


def _cfun(name, nargs):
    f = getattr(_libm, name)
    f.restype = ctypes.c_float
    f.argtypes = [ctypes.c_float] * nargs
    return f


_c_sinf = _cfun("sinf", 1)
_c_cosf = _cfun("cosf", 1)
_c_tanf = _cfun("tanf", 1)
_c_asinf = _cfun("asinf", 1)
_c_acosf = _cfun("acosf", 1)
_c_atanf = _cfun("atanf", 1)
_c_atan2f = _cfun("atan2f", 2)
_c_powf = _cfun("powf", 2)
_c_expf = _cfun("expf", 1)
_c_logf = _cfun("logf", 1)
_c_exp2f = _cfun("exp2f", 1)
_c_log2f = _cfun("log2f", 1)


def _libm_wrap(cf, nargs):
    if nargs == 1:
        def f(x):
            return _F32(cf(float(x)))
    else:
        def f(x, y):
            return _F32(cf(float(x), float(y)))
    return f


def _libm_jit(cname, nargs):
    sig = types.float32(*([types.float32] * nargs))
    ext = types.ExternalFunction(cname, sig)
    if nargs == 1:
        def s(x):
            return ext(x)
    else:
        def s(x, y):
            return ext(x, y)
    return numba.njit(s)


_TRANSC = {}
for _nm, _cf, _cn, _na in (("sin", _c_sinf, "sinf", 1), ("cos", _c_cosf, "cosf", 1),
                           ("tan", _c_tanf, "tanf", 1), ("asin", _c_asinf, "asinf", 1),
                           ("acos", _c_acosf, "acosf", 1), ("atan", _c_atanf, "atanf", 1),
                           ("atan2", _c_atan2f, "atan2f", 2), ("pow", _c_powf, "powf", 2),
                           ("exp", _c_expf, "expf", 1), ("log", _c_logf, "logf", 1),
                           ("exp2", _c_exp2f, "exp2f", 1), ("log2", _c_log2f, "log2f", 1)):
    _TRANSC[_nm] = (_libm_wrap(_cf, _na), _libm_jit(_cn, _na))


# --- llvmpipe's own transcendentals (gallivm lp_bld_arit.c, Mesa 22.3), ported ---
# NIR path (lp_bld_nir.c; gallivm_nir_options set no lower_fpow / lower_fsin):
#   exp2 -> lp_build_exp2;  log2 -> lp_build_log2_safe (= lp_build_log2_approx with
#   handle_edge_cases);  pow -> lp_build_pow = exp2(log2_safe(x) * y), x == 0 -> 0;
#   exp(x) = exp2(x * log2 e) and log(x) = log2(x) * (1/log2 e) (glsl_to_nir, nir_fmul_imm);
#   sin / cos -> lp_build_sin_or_cos (cephes sin_ps/cos_ps with fused range reduction);
#   tan = sin / cos (GLSL builtin, true division).
# lp_build_polynomial evaluates even and odd coefficients separately with
# lp_build_mad (llvm.fmuladd, fused on FMA CPUs):  odd*x + even, each a Horner
# chain in x^2.  lp_build_cmp is an *unordered* compare (NaN compares true).
# llvmpipe's fragment threads run with DAZ/FTZ: a denormal input acts as a signed zero
# (exp2(-1e-40) = 1.0, log2(1e-40) = -inf, sin(1e-40) = 0), so inputs go through _daz.

def _fmaf(a, b, c):
    return _fma_py(a, b, c)


overload(_fmaf, inline="always")(lambda a, b, c: (lambda a, b, c: _fma_intr(a, b, c)))

_I_SIGN = np.int32(-2147483648)
_I_EXPM = np.int32(0x7f800000)


def _daz(x):
    """Denormals-are-zero: a denormal float32 becomes the zero of its sign."""
    i = _bits(x)
    if (i & _I_EXPM) == np.int32(0):
        return _from_bits(i & _I_SIGN)
    return x


_dual(_daz)

_EXP2_C = tuple(_F32(c) for c in (1.0, 0.693153073200168932794, 0.240153617044375388211,
                                  0.0558263180532956664775, 0.00898934009049466391101,
                                  0.00187757667519147912699))    # EXP_POLY_DEGREE 5
_LOG2_C = tuple(_F32(c) for c in (2.88539009343309178325, 0.961791550404184197881,
                                  0.577440339438736392009, 0.403343858251329912514,
                                  0.406718052498846252698))      # LOG_POLY_DEGREE 4 (22.3)
_E0, _E1, _E2, _E3, _E4, _E5 = _EXP2_C
_L0, _L1, _L2, _L3, _L4 = _LOG2_C
_EXP2_HI = _F32(128.0)
_EXP2_LO = _F32(-126.99999)
_LOG2E = _F32(1.4426950408889634)
_LN2 = _F32(1.0 / 1.4426950408889634)        # glsl_to_nir: flog2(x) * (1.0 / M_LOG2E)
_NAN = _F32(np.nan)
_INF = _F32(np.inf)


def _s_exp2_lp(x):
    x = _daz(x)
    if x > _EXP2_HI:                  # min/max that keep NaN
        x = _EXP2_HI
    if x < _EXP2_LO:
        x = _EXP2_LO
    fl = _floor(x)
    fpart = x - fl
    ipart = np.int32(fl)
    expipart = _from_bits((ipart + np.int32(127)) << np.int32(23))
    x2 = fpart * fpart
    even = _fmaf(x2, _fmaf(x2, _E4, _E2), _E0)
    odd = _fmaf(x2, _fmaf(x2, _E5, _E3), _E1)
    return expipart * _fmaf(odd, fpart, even)


def _s_log2_lp(x):
    """lp_build_log2_safe: log2 via (m-1)/(m+1) and a degree-4 polynomial in its square."""
    x = _daz(x)
    i = _bits(x)
    logexp = float32(((i & _I_EXPM) >> np.int32(23)) - np.int32(127))
    mant = _from_bits((i & np.int32(0x007fffff)) | np.int32(0x3f800000))
    y = _fdiv(mant - _ONE, mant + _ONE)
    z = y * y
    z2 = z * z
    even = _fmaf(z2, _fmaf(z2, _L4, _L2), _L0)
    odd = _fmaf(z2, _L3, _L1)
    pz = _fmaf(odd, z, even)
    res = _fmaf(y, pz, logexp)
    if not (x < _INF):                # unordered >= inf (NaN too; overridden below)
        res = _INF
    if not (x < _ZERO or x > _ZERO):  # unordered == 0
        res = -_INF
    if not (x >= _ZERO):              # unordered < 0: negative or NaN
        res = _NAN
    return res


def _s_pow_lp(x, y):
    """lp_build_pow: exp2(log2_safe(x) * y), 0 where x == 0 (unordered: NaN x gives 0 too)."""
    x = _daz(x)
    r = _s_exp2_lp(_s_log2_lp(x) * _daz(y))
    if not (x < _ZERO or x > _ZERO):
        r = _ZERO
    return r


def _s_exp_lp(x): return _s_exp2_lp(_daz(x) * _LOG2E)
def _s_log_lp(x): return _s_log2_lp(x) * _LN2


# lp_build_sin_or_cos constants (cephes), each rounded to float32 as lp_build_const_vec does
_FOPI = _F32(1.27323954473516)
_DP1 = _F32(-0.78515625)
_DP2 = _F32(-2.4187564849853515625e-4)
_DP3 = _F32(-3.77489497744594108e-8)
_CP0 = _F32(2.443315711809948E-005)
_CP1 = _F32(-1.388731625493765E-003)
_CP2 = _F32(4.166664568298827E-002)
_SP0 = _F32(-1.9515295891E-4)
_SP1 = _F32(8.3321608736E-3)
_SP2 = _F32(-1.6666654611E-1)
_TWO31 = _F32(2147483648.0)


def _sincos_lp(a, is_cos):
    """lp_build_sin_or_cos, step by step (integer ops only on the low bits that matter, so
    int32 wrap-around and Numba's int64 promotion agree)."""
    a = _daz(a)
    ia = _bits(a)
    x_abs = _from_bits(ia & np.int32(0x7fffffff))
    scale_y = x_abs * _FOPI
    if scale_y < _TWO31:              # cvttps2dq: out of range / NaN -> 0x80000000
        emm2_i = np.int32(scale_y)
    else:
        emm2_i = _I_SIGN
    emm2_add = emm2_i + np.int32(1)
    emm2_and = emm2_add & np.int32(-2)
    y_2 = float32(emm2_and)
    if is_cos:
        emm2_2 = ((emm2_and & np.int32(7)) - np.int32(2)) & np.int32(7)
        neg = (emm2_2 & np.int32(4)) == np.int32(0)
    else:
        emm2_2 = emm2_and & np.int32(7)
        neg = (ia < np.int32(0)) != ((emm2_add & np.int32(4)) != np.int32(0))
    use_sin_poly = (emm2_2 & np.int32(2)) == np.int32(0)
    x_1 = _fmaf(y_2, _DP1, x_abs)
    x_2 = _fmaf(y_2, _DP2, x_1)
    x_3 = _fmaf(y_2, _DP3, x_2)
    z = x_3 * x_3
    y_6 = _fmaf(_fmaf(z, _CP0, _CP1), z, _CP2)
    y_8 = (y_6 * z) * z
    y_10 = (y_8 - z * _HALF) + _ONE
    y2_6 = _fmaf(_fmaf(z, _SP0, _SP1), z, _SP2)
    y2_9 = _fmaf(y2_6 * z, x_3, x_3)
    r = y2_9 if use_sin_poly else y_10
    if neg:
        r = -r
    r = r if r < _ONE else _ONE       # minps(r, 1): NaN -> 1
    r = r if r > -_ONE else -_ONE     # maxps(r, -1)
    if (ia & _I_EXPM) == _I_EXPM:     # inf / NaN input -> NaN
        r = _NAN
    return r


def _s_sin_lp(x): return _sincos_lp(x, False)
def _s_cos_lp(x): return _sincos_lp(x, True)
def _s_tan_lp(x): return _fdiv(_s_sin_lp(x), _s_cos_lp(x))   # GLSL builtin: sin / cos


for _f in (_s_exp2_lp, _s_log2_lp, _s_pow_lp, _s_exp_lp, _s_log_lp, _sincos_lp,
           _s_sin_lp, _s_cos_lp, _s_tan_lp):
    _dual(_f)


# --- asin / acos / atan: NIR-level polynomials (GLSL builtin_functions.cpp asin_expr;
# nir_builtin_builder.c nir_atan), evaluated by llvmpipe without fusion (lower_ffma32).
# fsign is lp_build_sgn: +-1 from the sign bit, 0 where x == 0 (unordered: NaN -> 0).
def _lp_sgn(x):
    if not (x < _ZERO or x > _ZERO):
        return _ZERO
    return -_ONE if _bits(x) < np.int32(0) else _ONE


_PI_2F = _F32(math.pi / 2)                      # M_PI_2f
_PI_4M1 = _F32(_F32(math.pi / 4) - _ONE)        # M_PI_4f - 1.0f (float arithmetic)
_ASIN_P = (_F32(0.086566724), _F32(-0.03102955))
_ACOS_P = (_F32(0.08132463), _F32(-0.02363318))
_AT1, _AT3, _AT5, _AT7, _AT9, _AT11 = (_F32(0.9999793128310355), _F32(-0.3326756418091246),
                                       _F32(0.1938924977115610), _F32(-0.1173503194786851),
                                       _F32(0.0536813784310406), _F32(-0.0121323213173444))
_MTWO = _F32(-2.0)


def _asin_expr(x, p0, p1):
    """sign(x) * (pi/2 - sqrt(1 - |x|) * (pi/2 + |x|*((pi/4 - 1) + |x|*(p0 + |x|*p1))))"""
    x = _daz(x)
    ax = _fabs(x)
    inner = _PI_2F + ax * (_PI_4M1 + ax * (p0 + ax * p1))
    return _lp_sgn(x) * (_PI_2F - _sqrt(_ONE - ax) * inner)


def _s_asin_nir(x): return _asin_expr(x, _ASIN_P[0], _ASIN_P[1])
def _s_acos_nir(x): return _PI_2F - _asin_expr(x, _ACOS_P[0], _ACOS_P[1])


def _s_atan_nir(x):
    """nir_atan after nir_opt_algebraic: the x^11 term becomes (x^9 * c11) * x^2 (the
    'fmul(fmul(a, b) used once, #c) -> fmul(fmul(a, c), b)' rule); no NaN fix-up in GL."""
    x = _daz(x)
    ax = _fabs(x)
    mn = ax if ax < _ONE else _ONE    # minps(|x|, 1)
    mx = ax if ax > _ONE else _ONE    # maxps(|x|, 1)
    t = _fdiv(mn, mx)
    t2 = t * t
    t3 = t2 * t
    t5 = t3 * t2
    t7 = t5 * t2
    t9 = t7 * t2
    t1 = _daz(t * _AT1)                # FTZ: only this term can be a lone denormal
    s = ((((t1 + t3 * _AT3) + t5 * _AT5) + t7 * _AT7) + t9 * _AT9) + (t9 * _AT11) * t2
    if not (_ONE >= ax):              # flt(1, |x|), unordered
        s = (s * _MTWO + _PI_2F) + s
    return s * _lp_sgn(x)


for _f in (_lp_sgn, _asin_expr, _s_asin_nir, _s_acos_nir, _s_atan_nir):
    _dual(_f)


# libm-based variants (the previous defaults), kept for comparison
_log2f = _TRANSC["log2"][0]
_log2f_j = _TRANSC["log2"][1]
overload(_log2f)(lambda x: (lambda x: _log2f_j(x)))


def _s_log2_libm(x):
    return _log2f(x)


def _s_log_mix(x): return _s_log2_libm(x) * _LN2


def _s_pow_mix(x, y):
    r = _s_exp2_lp(_s_log2_libm(x) * y)
    return _ZERO if x == _ZERO else r


for _f in (_s_log2_libm, _s_log_mix, _s_pow_mix):
    _dual(_f)


radians = _componentwise("radians", _s_radians, 1)
degrees = _componentwise("degrees", _s_degrees, 1)
# Defaults = best measured match to llvmpipe (notes/glsl-arithmetic.md):
sin = _componentwise("sin", _s_sin_lp, 1)        # ported lp_build_sin: bit-exact
cos = _componentwise("cos", _s_cos_lp, 1)        # ported lp_build_cos: bit-exact
tan = _componentwise("tan", _s_tan_lp, 1)        # sin / cos of the ports
asin = _componentwise("asin", _s_asin_nir, 1)    # GLSL asin_expr polynomial: bit-exact
acos = _componentwise("acos", _s_acos_nir, 1)    # pi/2 - asin_expr: bit-exact
_atan1 = _componentwise("atan", _s_atan_nir, 1)  # nir_atan (after opt_algebraic): bit-exact
_atan2 = _componentwise("atan", _TRANSC["atan2"][0], 2, _TRANSC["atan2"][1])   # libm: NOT ported
pow = _componentwise("pow", _s_pow_lp, 2)        # ported lp_build_pow: bit-exact
exp = _componentwise("exp", _s_exp_lp, 1)        # ported lp_build_exp2: bit-exact
log = _componentwise("log", _s_log_lp, 1)        # ported lp_build_log2_safe * ln2: bit-exact
exp2 = _componentwise("exp2", _s_exp2_lp, 1)     # ported lp_build_exp2: bit-exact
log2 = _componentwise("log2", _s_log2_lp, 1)     # ported lp_build_log2_safe: bit-exact
sqrt = _componentwise("sqrt", _s_sqrt, 1)
inversesqrt = _componentwise("inversesqrt", _s_inversesqrt, 1)
abs = _componentwise("abs", _s_abs, 1)
sign = _componentwise("sign", _s_sign, 1)
floor = _componentwise("floor", _s_floor, 1)
ceil = _componentwise("ceil", _s_ceil, 1)
trunc = _componentwise("trunc", _s_trunc, 1)
round = _componentwise("round", _s_round, 1)
roundEven = _componentwise("roundEven", _s_round, 1)
fract = _componentwise("fract", _s_fract, 1)
mod = _componentwise("mod", _s_mod, 2)
min = _componentwise("min", _s_min, 2)
max = _componentwise("max", _s_max, 2)
clamp = _componentwise("clamp", _s_clamp, 3)
mix = _componentwise("mix", _s_mix, 3)
step = _componentwise("step", _s_step, 2)
smoothstep = _componentwise("smoothstep", _s_smoothstep, 3)


def atan(y, x=None):
    """GLSL atan(y_over_x) or atan(y, x)."""
    if x is None:
        return _atan1(y)
    return _atan2(y, x)


@overload(atan)
def _ov_atan(y, x=None):
    if x is None or isinstance(x, types.NoneType) or isinstance(x, types.Omitted):
        def impl(y, x=None):
            return _atan1(y)
    else:
        def impl(y, x=None):
            return _atan2(y, x)
    return impl


# ---------------------------------------------------------------------------
# Geometric built-ins: dialect functions shared by both modes
# ---------------------------------------------------------------------------
# llvmpipe sums dot products from the last component down (measured, see notes).
def _dot2(a, b): return a.y * b.y + a.x * b.x
def _dot3(a, b): return (a.z * b.z + a.y * b.y) + a.x * b.x
def _dot4(a, b): return ((a.w * b.w + a.z * b.z) + a.y * b.y) + a.x * b.x


_DOTS = {2: _dot2, 3: _dot3, 4: _dot4}


def _dots(a, b):
    return a * b


def _length_v(v): return _sqrt(dot(v, v))
def _distance_v(a, b): return length(a - b)
def _normalize_v(v): return v * _fdiv(_ONE, _sqrt(dot(v, v)))


def _cross_v(a, b):
    return vec3(a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y)


def _faceforward_v(n, i, nref):
    return n if dot(nref, i) < _ZERO else -n


def _reflect_v(i, n):
    return i - (_TWO * dot(n, i)) * n


def _refract_v(i, n, eta):
    eta = float32(eta)
    d = dot(n, i)
    k = _ONE - eta * (eta * (_ONE - d * d))
    if k < _ZERO:
        return i * _ZERO + _ZERO
    return eta * i - (eta * d + _sqrt(k)) * n


def _check_vecs(name, args, same=True):
    ns = set()
    for a in args:
        if not isinstance(a, _Vec):
            raise TypeError(f"{name}({', '.join(_pyname(x) if isinstance(x, _Value) or _is_scalar(x) else type(x).__name__ for x in args)}): expects vectors")
        ns.add(a.size)
    if same and len(ns) > 1:
        raise TypeError(f"{name}({', '.join(_pyname(x) for x in args)}): sizes differ")


def dot(a, b):
    """dot(x, y): float32, summed ((x3*y3 + x2*y2) + x1*y1) + x0*y0 like llvmpipe."""
    if _is_scalar(a) and _is_scalar(b):
        return _f32(a) * _f32(b)
    _check_vecs("dot", (a, b))
    return _DOTS[a.size](a, b)


def length(v):
    if _is_scalar(v):
        return _fabs(v)
    _check_vecs("length", (v,))
    return _length_v(v)


def distance(a, b):
    if _is_scalar(a) and _is_scalar(b):
        return _fabs(_f32(a) - _f32(b))
    _check_vecs("distance", (a, b))
    return _distance_v(a, b)


def normalize(v):
    if _is_scalar(v):
        return _s_sign(_f32(v))
    _check_vecs("normalize", (v,))
    return _normalize_v(v)


def cross(a, b):
    if not (isinstance(a, vec3) and isinstance(b, vec3)):
        raise TypeError(f"cross({_pyname(a)}, {_pyname(b)}): expects vec3, vec3")
    return _cross_v(a, b)


def faceforward(n, i, nref):
    if _is_scalar(n):
        return _f32(n) if _f32(nref) * _f32(i) < _ZERO else -_f32(n)
    _check_vecs("faceforward", (n, i, nref))
    return _faceforward_v(n, i, nref)


def reflect(i, n):
    if _is_scalar(i):
        i, n = _f32(i), _f32(n)
        return i - (_TWO * (n * i)) * n
    _check_vecs("reflect", (i, n))
    return _reflect_v(i, n)


def refract(i, n, eta):
    _check_vecs("refract", (i, n))
    return _refract_v(i, n, eta)


def _nb_vecs(name, tys, same=True):
    if not all(isinstance(t, VecType) for t in tys):
        raise TypingError(f"{name}({', '.join(map(_tname, tys))}): expects vectors")
    if same and len({t.n for t in tys}) > 1:
        raise TypingError(f"{name}({', '.join(map(_tname, tys))}): sizes differ")


@overload(dot)
def _ov_dot(a, b):
    if _is_num(a) and _is_num(b):
        return lambda a, b: float32(a) * float32(b)
    _nb_vecs("dot", (a, b))
    return _DOTS[a.n]


@overload(length)
def _ov_length(v):
    if _is_num(v):
        return lambda v: _fabs(v)
    _nb_vecs("length", (v,))
    return _length_v


@overload(distance)
def _ov_distance(a, b):
    if _is_num(a) and _is_num(b):
        return lambda a, b: _fabs(float32(a) - float32(b))
    _nb_vecs("distance", (a, b))
    return _distance_v


@overload(normalize)
def _ov_normalize(v):
    if _is_num(v):
        return lambda v: _SIGN_J(float32(v))
    _nb_vecs("normalize", (v,))
    return _normalize_v


_SIGN_J = sign._jscalar


@overload(cross)
def _ov_cross(a, b):
    if not (a == VEC_T[3] and b == VEC_T[3]):
        raise TypingError(f"cross({_tname(a)}, {_tname(b)}): expects vec3, vec3")
    return _cross_v


@overload(faceforward)
def _ov_faceforward(n, i, nref):
    _nb_vecs("faceforward", (n, i, nref))
    return _faceforward_v


@overload(reflect)
def _ov_reflect(i, n):
    _nb_vecs("reflect", (i, n))
    return _reflect_v


@overload(refract)
def _ov_refract(i, n, eta):
    _nb_vecs("refract", (i, n))
    _scalar_arg_check("refract", eta)
    return _refract_v


# --- matrices ---
def _transpose2(m):
    return mat2(m[0].x, m[1].x, m[0].y, m[1].y)


def _transpose3(m):
    return mat3(m[0].x, m[1].x, m[2].x, m[0].y, m[1].y, m[2].y, m[0].z, m[1].z, m[2].z)


def _transpose4(m):
    return mat4(m[0].x, m[1].x, m[2].x, m[3].x, m[0].y, m[1].y, m[2].y, m[3].y,
                m[0].z, m[1].z, m[2].z, m[3].z, m[0].w, m[1].w, m[2].w, m[3].w)


def _det2(m):
    return m[0].x * m[1].y - m[1].x * m[0].y


def _det3(m):
    # Mesa builtin_functions.cpp order, expansion along column 0 (measured exact)
    a, b, c = m[0], m[1], m[2]
    f1 = b.y * c.z - b.z * c.y
    f2 = b.x * c.z - b.z * c.x
    f3 = b.x * c.y - b.y * c.x
    return (a.x * f1 - a.y * f2) + a.z * f3


def _det4(m):
    # Mesa/GLM order: cofactors of column 0, then dot (summed w..x) (measured exact)
    a, b, c, d = m[0], m[1], m[2], m[3]
    sf0 = c.z * d.w - d.z * c.w
    sf1 = c.y * d.w - d.y * c.w
    sf2 = c.y * d.z - d.y * c.z
    sf3 = c.x * d.w - d.x * c.w
    sf4 = c.x * d.z - d.x * c.z
    sf5 = c.x * d.y - d.x * c.y
    cof = vec4((b.y * sf0 - b.z * sf1) + b.w * sf2,
               -((b.x * sf0 - b.z * sf3) + b.w * sf4),
               (b.x * sf1 - b.y * sf3) + b.w * sf5,
               -((b.x * sf2 - b.y * sf4) + b.z * sf5))
    return dot(a, cof)


def _inverse2(m):
    r = _fdiv(_ONE, determinant(m))
    return mat2(m[1].y * r, -m[0].y * r, -m[1].x * r, m[0].x * r)


def _inverse3(m):
    a, b, c = m[0], m[1], m[2]
    r = _fdiv(_ONE, determinant(m))
    return mat3((b.y * c.z - c.y * b.z) * r, -(a.y * c.z - c.y * a.z) * r, (a.y * b.z - b.y * a.z) * r,
                -(b.x * c.z - c.x * b.z) * r, (a.x * c.z - c.x * a.z) * r, -(a.x * b.z - b.x * a.z) * r,
                (b.x * c.y - c.x * b.y) * r, -(a.x * c.y - c.x * a.y) * r, (a.x * b.y - b.x * a.y) * r)


def _inverse4(m):
    a, b, c, d = m[0], m[1], m[2], m[3]
    s0 = a.x * b.y - b.x * a.y
    s1 = a.x * b.z - b.x * a.z
    s2 = a.x * b.w - b.x * a.w
    s3 = a.y * b.z - b.y * a.z
    s4 = a.y * b.w - b.y * a.w
    s5 = a.z * b.w - b.z * a.w
    c5 = c.z * d.w - d.z * c.w
    c4 = c.y * d.w - d.y * c.w
    c3 = c.y * d.z - d.y * c.z
    c2 = c.x * d.w - d.x * c.w
    c1 = c.x * d.z - d.x * c.z
    c0 = c.x * d.y - d.x * c.y
    det = ((((s0 * c5 - s1 * c4) + s2 * c3) + s3 * c2) - s4 * c1) + s5 * c0
    r = _fdiv(_ONE, det)
    return mat4(
        ((b.y * c5 - b.z * c4) + b.w * c3) * r,
        ((-a.y * c5 + a.z * c4) - a.w * c3) * r,
        ((d.y * s5 - d.z * s4) + d.w * s3) * r,
        ((-c.y * s5 + c.z * s4) - c.w * s3) * r,
        ((-b.x * c5 + b.z * c2) - b.w * c1) * r,
        ((a.x * c5 - a.z * c2) + a.w * c1) * r,
        ((-d.x * s5 + d.z * s2) - d.w * s1) * r,
        ((c.x * s5 - c.z * s2) + c.w * s1) * r,
        ((b.x * c4 - b.y * c2) + b.w * c0) * r,
        ((-a.x * c4 + a.y * c2) - a.w * c0) * r,
        ((d.x * s4 - d.y * s2) + d.w * s0) * r,
        ((-c.x * s4 + c.y * s2) - c.w * s0) * r,
        ((-b.x * c3 + b.y * c1) - b.z * c0) * r,
        ((a.x * c3 - a.y * c1) + a.z * c0) * r,
        ((-d.x * s3 + d.y * s1) - d.z * s0) * r,
        ((c.x * s3 - c.y * s1) + c.z * s0) * r)


_TRANSPOSE = {2: _transpose2, 3: _transpose3, 4: _transpose4}
_DET = {2: _det2, 3: _det3, 4: _det4}
_INVERSE = {2: _inverse2, 3: _inverse3, 4: _inverse4}


def _matcomp2(a, b): return mat2(a[0] * b[0], a[1] * b[1])
def _matcomp3(a, b): return mat3(a[0] * b[0], a[1] * b[1], a[2] * b[2])
def _matcomp4(a, b): return mat4(a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3])


_MATCOMP = {2: _matcomp2, 3: _matcomp3, 4: _matcomp4}


def _pymat(name, m):
    if not isinstance(m, _Mat):
        raise TypeError(f"{name}({_pyname(m) if isinstance(m, _Value) else type(m).__name__}): expects a matrix")
    return m.dim


def transpose(m): return _TRANSPOSE[_pymat("transpose", m)](m)
def determinant(m): return _DET[_pymat("determinant", m)](m)
def inverse(m): return _INVERSE[_pymat("inverse", m)](m)


def matrixCompMult(a, b):
    n = _pymat("matrixCompMult", a)
    if _pymat("matrixCompMult", b) != n:
        raise TypeError(f"matrixCompMult({a.glsl_name}, {b.glsl_name}): sizes differ")
    return _MATCOMP[n](a, b)


def _ov_mat(name, table):
    def ov(m):
        if not isinstance(m, MatType):
            raise TypingError(f"{name}({_tname(m)}): expects a matrix")
        return table[m.n]
    return ov


overload(transpose)(_ov_mat("transpose", _TRANSPOSE))
overload(determinant)(_ov_mat("determinant", _DET))
overload(inverse)(_ov_mat("inverse", _INVERSE))


@overload(matrixCompMult)
def _ov_matcomp(a, b):
    if not (isinstance(a, MatType) and isinstance(b, MatType) and a.n == b.n):
        raise TypingError(f"matrixCompMult({_tname(a)}, {_tname(b)}): expects two same-size matrices")
    return _MATCOMP[a.n]


# ---------------------------------------------------------------------------
# Loaders / storers for flat float32 (and int32) arrays
# ---------------------------------------------------------------------------
def load_float(a, i): return float32(a[i])
def load_int(a, i): return np.int32(a[i])
def load_vec2(a, i): return vec2(a[i], a[i + 1])
def load_vec3(a, i): return vec3(a[i], a[i + 1], a[i + 2])
def load_vec4(a, i): return vec4(a[i], a[i + 1], a[i + 2], a[i + 3])
def load_mat2(a, i): return mat2(a[i], a[i + 1], a[i + 2], a[i + 3])


def load_mat3(a, i):
    return mat3(a[i], a[i + 1], a[i + 2], a[i + 3], a[i + 4], a[i + 5],
                a[i + 6], a[i + 7], a[i + 8])


def load_mat4(a, i):
    return mat4(a[i], a[i + 1], a[i + 2], a[i + 3], a[i + 4], a[i + 5], a[i + 6], a[i + 7],
                a[i + 8], a[i + 9], a[i + 10], a[i + 11], a[i + 12], a[i + 13], a[i + 14],
                a[i + 15])


def store_float(a, i, x):
    a[i] = x


def store_int(a, i, x):
    a[i] = x


def store_vec2(a, i, v):
    a[i] = v.x
    a[i + 1] = v.y


def store_vec3(a, i, v):
    a[i] = v.x
    a[i + 1] = v.y
    a[i + 2] = v.z


def store_vec4(a, i, v):
    a[i] = v.x
    a[i + 1] = v.y
    a[i + 2] = v.z
    a[i + 3] = v.w


def store_mat2(a, i, m):
    store_vec2(a, i, m[0])
    store_vec2(a, i + 2, m[1])


def store_mat3(a, i, m):
    store_vec3(a, i, m[0])
    store_vec3(a, i + 3, m[1])
    store_vec3(a, i + 6, m[2])


def store_mat4(a, i, m):
    store_vec4(a, i, m[0])
    store_vec4(a, i + 4, m[1])
    store_vec4(a, i + 8, m[2])
    store_vec4(a, i + 12, m[3])


for _f in (load_float, load_int, load_vec2, load_vec3, load_vec4, load_mat2, load_mat3,
           load_mat4, store_float, store_int, store_vec2, store_vec3, store_vec4,
           store_mat2, store_mat3, store_mat4):
    _dual(_f)

LOADERS = {"float": load_float, "int": load_int, "vec2": load_vec2, "vec3": load_vec3,
           "vec4": load_vec4, "mat2": load_mat2, "mat3": load_mat3, "mat4": load_mat4}
STORERS = {"float": store_float, "int": store_int, "vec2": store_vec2, "vec3": store_vec3,
           "vec4": store_vec4, "mat2": store_mat2, "mat3": store_mat3, "mat4": store_mat4}
TYPES = {"float": float32, "int": np.int32, "vec2": vec2, "vec3": vec3, "vec4": vec4,
         "mat2": mat2, "mat3": mat3, "mat4": mat4}
SIZES = {"float": 1, "int": 1, "vec2": 2, "vec3": 3, "vec4": 4, "mat2": 4, "mat3": 9,
         "mat4": 16}

_ANNOT = {float: "float", int: "int", np.float32: "float", np.int32: "int",
          "float": "float", "int": "int"}


def type_name(annotation):
    """GLSL type name of a shader parameter annotation (vec3 -> 'vec3', float -> 'float')."""
    if isinstance(annotation, type) and issubclass(annotation, _Value):
        return annotation.glsl_name
    if isinstance(annotation, str) and annotation in TYPES:
        return annotation
    try:
        return _ANNOT[annotation]
    except (KeyError, TypeError):
        raise TypeError(f"not a shader type annotation: {annotation!r}") from None

# The rest of the dialect (interpolation qualifiers, discard), so shaders need only this one import.
from .dialect import discard, flat, noperspective, smooth  # noqa: E402

__all__ += ["smooth", "flat", "noperspective", "discard"]

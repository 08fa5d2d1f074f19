"""The dialect's value types in plain Python (debug mode): vec2-4, ivec2-4, uvec2-4, bvec2-4 and mat2-4 as
small immutable ``__slots__`` classes (float32 components; ints as Python ints held in 32 bits, as
shading/integer.py computes them), with swizzles, constructors and operators that
round every step to float32 exactly as the compiled code does (pipeline.shading.numba_types makes
the same classes Numba value types), and the opaque sampler types. Also the type facts the rest of the
pipeline uses: TYPES, SAMPLERS, size() and is_integer()."""
import math
from collections import namedtuple
import operator

import numpy as np

from . import integer

float32 = np.float32
_F32 = np.float32

# float32 constants shared by the built-ins (module globals are compile-time constants to Numba)
_ZERO = _F32(0.0)
_ONE = _F32(1.0)
_TWO = _F32(2.0)
_THREE = _F32(3.0)
_HALF = _F32(0.5)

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
                if max(idx) < n:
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


def _pyname(x):
    """GLSL type name of a dialect value or scalar, for error messages."""
    return x.glsl_name if isinstance(x, _Value) else "float"


class _Value:
    __slots__ = ("_c",)
    __array_ufunc__ = None        # numpy scalars defer to our reflected ops
    size = 0
    glsl_name = ""

    def __setattr__(self, name, value):
        if name == "_c":
            object.__setattr__(self, name, value)
        else:
            raise AttributeError(f"{self.glsl_name} is immutable (cannot set .{name})")

    def __init_subclass__(cls, components=None, dim=None, **kwargs):
        """A concrete type (vec3, mat4, ...): its component count, matrix dimension and GLSL name."""
        super().__init_subclass__(**kwargs)
        if components is not None:
            cls.size, cls.glsl_name = components, cls.__name__
        if dim is not None:
            cls.dim = dim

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
    if isinstance(a, (_Vec, _BVec, _IntVec)):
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


def _flatten(args, component="float"):
    """The components of constructor arguments, in order, each converted to `component` (GLSL 5.4.1)."""
    convert = _CONVERSIONS[component]
    comps = []
    for a in args:
        comps.extend(convert(c) for c in (a._c if isinstance(a, _Value) else (a,)))
    return comps


def _is_float(x):
    return isinstance(x, (float, np.floating))


# one component converted to a scalar type (GLSL 5.4.1): bool -> 1 or 0; float -> int truncates; int <-> uint keeps
# the bits; a number -> bool is != 0. The Numba constructors call the same functions (numba_types._convert).
_CONVERSIONS = {
    "float": _f32,
    "int": lambda c: integer.int_of_float(c) if _is_float(c) else integer.int_wrap(int(c)),
    "uint": lambda c: integer.uint_of_float(c) if _is_float(c) else integer.uint_wrap(int(c)),
    "bool": bool,
}


class _Vec(_Value):
    __slots__ = ()
    component = "float"

    def __init__(self, *args):
        """GLSL 5.4.2: one scalar broadcast, or the arguments' components in order (enough of them, the extra
        ones of the last dropped), each converted to the vector's component type; bvecs and ivecs too."""
        n = self.size
        plan = _ctor_plan(self.glsl_name, n, False, [_pydesc(a) for a in args])
        components = _flatten(args, self.component)
        self._c = tuple(components * n if plan == "broadcast" else components[:n])

    def __getattr__(self, name):
        idx = _swizzle(name, self.size)
        if idx is None:
            raise AttributeError(f"{self.glsl_name} has no component or swizzle {name!r}")
        c = self._c
        if len(idx) == 1:
            return c[idx[0]]
        return self._family[len(idx)]._make(c[i] for i in idx)        # vecN or bvecN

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
        self._c = tuple(_flatten(args)[:n * n])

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


class vec2(_Vec, components=2):
    __slots__ = ()


class vec3(_Vec, components=3):
    __slots__ = ()


class vec4(_Vec, components=4):
    __slots__ = ()


class mat2(_Mat, components=4, dim=2):
    __slots__ = ()


class mat3(_Mat, components=9, dim=3):
    __slots__ = ()


class mat4(_Mat, components=16, dim=4):
    __slots__ = ()


class _BVec(_Value):
    """bvec2-4: vectors of bools (GLSL 4.1.5), made by the constructors and the vector relational built-ins
    (lessThan, equal, ...), read by any(), all(), swizzles and indexing; no arithmetic."""
    __slots__ = ()
    component = "bool"

    __init__, __getattr__, __getitem__, __len__, __iter__ = (_Vec.__init__, _Vec.__getattr__, _Vec.__getitem__,
                                                             _Vec.__len__, _Vec.__iter__)   # as vecs have

    def __bool__(self):
        raise TypeError(f"a {self.glsl_name} is not a condition: use any() or all()")

    def __repr__(self):
        return f"{self.glsl_name}({', '.join(str(c).lower() for c in self._c)})"

    def __reduce__(self):
        return (type(self), self._c)


class bvec2(_BVec, components=2):
    __slots__ = ()


class bvec3(_BVec, components=3):
    __slots__ = ()


class bvec4(_BVec, components=4):
    __slots__ = ()


# GLSL's integer operators per component, as llvmpipe computes them (shading/integer.py); plain functions, which
# the Numba operators compile too (numba_types)
_BITWISE = {"&": lambda a, b: a & b, "|": lambda a, b: a | b, "^": lambda a, b: a ^ b}
_SIGNED_OPERATORS = {"+": lambda a, b: integer.int_wrap(a + b), "-": lambda a, b: integer.int_wrap(a - b),
                     "*": lambda a, b: integer.int_wrap(a * b), "//": integer.int_divide, "%": integer.int_remainder,
                     "<<": integer.shift_left, ">>": integer.shift_right, **_BITWISE}
_UNSIGNED_OPERATORS = {"+": lambda a, b: integer.uint_wrap(a + b), "-": lambda a, b: integer.uint_wrap(a - b),
                       "*": lambda a, b: integer.uint_wrap(a * b), "//": integer.uint_divide,
                       "%": integer.uint_remainder, "<<": integer.uint_shift_left, ">>": integer.uint_shift_right,
                       **_BITWISE}


class _IntVec(_Value):
    """ivec2-4 and uvec2-4: vectors of 32-bit ints, signed or unsigned, with GLSL's integer operators
    (wrapping + - *, llvmpipe's // and %, shifts, & | ^ ~) on two vectors of one type or a vector and a
    scalar. The shift count may be of either signedness (GLSL 5.9)."""
    __slots__ = ()
    component = "int"

    __init__, __getattr__, __getitem__, __len__, __iter__ = (_Vec.__init__, _Vec.__getattr__, _Vec.__getitem__,
                                                             _Vec.__len__, _Vec.__iter__)

    def __repr__(self):
        return f"{self.glsl_name}({', '.join(str(int(c)) for c in self._c)})"

    def __reduce__(self):
        return (type(self), tuple(int(c) for c in self._c))

    def _operands(self, other, symbol, reflected):
        shift = symbol in ("<<", ">>")
        if isinstance(other, _IntVec) and other.size == self.size and (type(other) is type(self) or shift):
            theirs = other._c
        elif isinstance(other, (int, np.integer)) and not isinstance(other, (bool, np.bool_)):
            theirs = (int(other),) * self.size
        else:
            a, b = (_pyname(other), self.glsl_name) if reflected else (self.glsl_name, _pyname(other))
            raise TypeError(f"{a} {symbol} {b}: not defined")
        return (theirs, self._c) if reflected else (self._c, theirs)

    def _operation(self, other, symbol, reflected=False):
        left, right = self._operands(other, symbol, reflected)
        result_type = type(other) if reflected and isinstance(other, _IntVec) else type(self)
        function = (_UNSIGNED_OPERATORS if result_type.component == "uint" else _SIGNED_OPERATORS)[symbol]
        return result_type._make(function(a, b) for a, b in zip(left, right))

    def __truediv__(self, o):
        raise TypeError(f"{self.glsl_name} / {_pyname(o)}: Python and GLSL disagree on /; write // for GLSL's "
                        "integer division")

    __rtruediv__ = __truediv__

    def __neg__(self):
        return self._operation(0, "-", True)

    def __invert__(self):
        wrap = integer.uint_wrap if self.component == "uint" else int
        return self._make(wrap(~c) for c in self._c)


for _method, _symbol in (("add", "+"), ("sub", "-"), ("mul", "*"), ("floordiv", "//"), ("mod", "%"), ("lshift", "<<"),
                         ("rshift", ">>"), ("and", "&"), ("or", "|"), ("xor", "^")):
    setattr(_IntVec, f"__{_method}__", lambda self, other, symbol=_symbol: self._operation(other, symbol))
    setattr(_IntVec, f"__r{_method}__", lambda self, other, symbol=_symbol: self._operation(other, symbol, True))


class ivec2(_IntVec, components=2):
    __slots__ = ()


class ivec3(_IntVec, components=3):
    __slots__ = ()


class ivec4(_IntVec, components=4):
    __slots__ = ()


class _UIntVec(_IntVec):
    __slots__ = ()
    component = "uint"


class uvec2(_UIntVec, components=2):
    __slots__ = ()


class uvec3(_UIntVec, components=3):
    __slots__ = ()


class uvec4(_UIntVec, components=4):
    __slots__ = ()


class uint:
    """GLSL's uint, a 32-bit unsigned int: the annotation of a uint attribute, uniform, varying or local, and
    the conversion `uint(x)` (a float is truncated, an int keeps its bits). Its values are Python ints from 0
    to 2**32 - 1; a literal next to a uint is one (`u + 1`; GLSL writes 1u)."""

    def __new__(cls, value):
        return _CONVERSIONS["uint"](value)


_VECS = {2: vec2, 3: vec3, 4: vec4}
_BVECS = {2: bvec2, 3: bvec3, 4: bvec4}
_IVECS = {2: ivec2, 3: ivec3, 4: ivec4}
_UVECS = {2: uvec2, 3: uvec3, 4: uvec4}
_Vec._family, _BVec._family, _IntVec._family, _UIntVec._family = _VECS, _BVECS, _IVECS, _UVECS
_MATS = {2: mat2, 3: mat3, 4: mat4}

# ---------------------------------------------------------------------------
# Type facts, declared once
# ---------------------------------------------------------------------------
# GLSL type name -> Python annotation (bool is a shader type too, but has no dialect class)
TYPES = {"float": float32, "int": np.int32, "uint": uint, "vec2": vec2, "vec3": vec3, "vec4": vec4,
         "ivec2": ivec2, "ivec3": ivec3, "ivec4": ivec4, "uvec2": uvec2, "uvec3": uvec3, "uvec4": uvec4,
         "bvec2": bvec2, "bvec3": bvec3, "bvec4": bvec4, "mat2": mat2, "mat3": mat3, "mat4": mat4}
SCALAR_NAMES = {float: "float", int: "int", bool: "bool", np.float32: "float", np.int32: "int",
                uint: "uint"}      # annotation -> GLSL

# The scalar and vector types, by component: vecN are float, ivecN int, uvecN uint, bvecN bool (GLSL 4.1).
SCALAR_TYPES = ("float", "int", "uint", "bool")
_VECTOR_PREFIX = {"float": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}
VECTOR_TYPES = tuple(f"{prefix}{n}" for prefix in _VECTOR_PREFIX.values() for n in (2, 3, 4))
INTEGER_TYPES = ("int", "uint", "ivec2", "ivec3", "ivec4", "uvec2", "uvec3", "uvec4")
MATRIX_TYPES = ("mat2", "mat3", "mat4")


class _Sampler:
    """An opaque sampler type (GLSL 4.1.7): the annotation of a uniform that names a texture unit
    (`tex: sampler2D`, set with `prog["tex"].value = 0`), passed to the texture functions and to helpers.
    Its value in a running shader is the texture bound to that unit (pipeline.sampling.binding)."""

    def __init__(self):
        raise TypeError(f"{self.glsl_name} is a uniform's type: a shader cannot make one")


SamplerType = namedtuple("SamplerType", "result coordinate size target")
SamplerType.__doc__ = """What texture() returns, the components of its coordinate and of textureSize's result,
and the target (sampling.texture_state.VIEWS: 2D, cube, array, 3D, shadow, ms)."""
SAMPLERS = {"sampler2D": SamplerType("vec4", 2, 2, "2D"), "isampler2D": SamplerType("ivec4", 2, 2, "2D"),
            "usampler2D": SamplerType("uvec4", 2, 2, "2D"), "samplerCube": SamplerType("vec4", 3, 2, "cube"),
            "sampler2DArray": SamplerType("vec4", 3, 3, "array"), "sampler3D": SamplerType("vec4", 3, 3, "3D"),
            # the coordinate's third component is the depth reference
            "sampler2DShadow": SamplerType("float", 3, 2, "shadow"),
            # a multisampled texture's samples, read by texelFetch(sampler, pixel, sample) only
            "sampler2DMS": SamplerType("vec4", 2, 2, "ms"), "isampler2DMS": SamplerType("ivec4", 2, 2, "ms"),
            "usampler2DMS": SamplerType("uvec4", 2, 2, "ms")}
SAMPLER_TYPES = {name: type(name, (_Sampler,), {"glsl_name": name, "__doc__": f"GLSL's {name}."})
                 for name in SAMPLERS}


def vector_type(component, n):
    """The type of n components of a scalar type: ("int", 3) -> "ivec3"; n == 1 -> the scalar itself."""
    return component if n == 1 else f"{_VECTOR_PREFIX[component]}{n}"


def component_type(type_name):
    """The scalar type of a scalar's, vector's or matrix's components, else None."""
    if type_name in SCALAR_TYPES:
        return type_name
    if type_name in MATRIX_TYPES:
        return "float"
    if type_name in VECTOR_TYPES:
        return next(c for c, prefix in _VECTOR_PREFIX.items() if type_name[:-1] == prefix)
    return None


def vector_size(type_name):
    """1 for a scalar, N for a vecN, ivecN, uvecN or bvecN."""
    return int(type_name[-1]) if type_name in VECTOR_TYPES else 1


def type_name_of(annotation):
    """The GLSL name of a type as a shader annotates it (float, vec3, array(vec3, 4), a @struct), or None."""
    if isinstance(annotation, ArrayType) or is_struct(annotation):
        return annotation.glsl_name
    if isinstance(annotation, type):
        if annotation in SCALAR_NAMES:
            return SCALAR_NAMES[annotation]
        if issubclass(annotation, _Sampler):
            return annotation.glsl_name
        for name, cls in TYPES.items():
            if annotation is cls:
                return name
    return None


class ArrayType:
    """`array(T, N)`: the type of a uniform or local array of N values of T (GLSL's `T name[N]`). Called, it
    makes an array value, a tuple of N values of T: `array(float, 4)(0.1, 0.2, 0.3, 0.4)`."""
    __slots__ = ("element", "length", "glsl_name")

    def __init__(self, element, length):
        element_name = type_name_of(element)
        if element_name is None:
            raise TypeError(f"array({element!r}, {length!r}): the element type must be a shader type (float, int, "
                            "uint, bool, a vector or matN)")
        if not isinstance(length, (int, np.integer)) or isinstance(length, bool) or length < 1:
            raise TypeError(f"array({element_name}, {length!r}): the length must be an int of at least 1")
        self.element, self.length = element, int(length)
        self.glsl_name = f"{element_name}[{self.length}]"

    def __eq__(self, other):
        return isinstance(other, ArrayType) and other.glsl_name == self.glsl_name

    def __hash__(self):
        return hash(self.glsl_name)

    def __repr__(self):
        return f"array({self.glsl_name.split('[')[0]}, {self.length})"

    def __call__(self, *values):
        if len(values) != self.length:
            raise TypeError(f"{self!r}() takes {self.length} values, given {len(values)}")
        element = self.element
        convert = _CONVERSIONS.get(type_name_of(element))
        return tuple(convert(v) if convert else v for v in values)


def struct(cls):
    """`@struct` over a class whose annotations are its members, in order (GLSL 4.1.8): the type of a local,
    a helper's parameter or result, an array element. Its values are named tuples, built as
    `Light(pos, colour)` and read as `light.pos`; `light.pos = ...` rebuilds the value (in both modes)."""
    import collections
    import inspect
    members, nested = [], []
    for name, annotation in inspect.get_annotations(cls, eval_str=True).items():
        member_type = type_name_of(annotation)
        if member_type is None:
            raise TypeError(f"struct {cls.__name__}: member {name} is {annotation!r}, not a shader type")
        members.append((name, member_type))
        element = annotation.element if isinstance(annotation, ArrayType) else annotation
        if is_struct(element):
            nested.append(element)
    if not members:
        raise TypeError(f"struct {cls.__name__} has no members (annotate them: `pos: vec3`)")
    value_type = collections.namedtuple(cls.__name__, [name for name, _ in members])
    value_type.__module__, value_type.__qualname__ = cls.__module__, cls.__qualname__
    value_type.__doc__ = cls.__doc__
    value_type.glsl_name, value_type.glsl_members = cls.__name__, tuple(members)
    value_type.glsl_nested = tuple(nested)            # the structs among its members' types
    sizes = {n.glsl_name: n.glsl_size for n in nested}
    value_type.glsl_size = sum(size_with_structs(member_type, sizes) for _, member_type in members)
    return value_type


def size_with_structs(type_name, struct_sizes):
    """Components of a type that may be or hold a struct, given {struct name: its components}."""
    parts = array_parts(type_name)
    if parts is not None:
        return size_with_structs(parts[0], struct_sizes) * parts[1]
    return struct_sizes[type_name] if type_name in struct_sizes else size(type_name)


def struct_leaves(cls, prefix, offset=0):
    """The (name, type, offset) of every value a uniform of struct `cls` holds, as OpenGL names them
    (`light.pos`, `lights[1].material.shine`; an array of plain values is one leaf, `light.weights`), with
    its offset in the uniform's flat storage."""
    leaves = []
    nested = {n.glsl_name: n for n in cls.glsl_nested}
    for name, member_type in cls.glsl_members:
        element, length = array_parts(member_type) or (member_type, None)
        if element in nested:
            for k in range(length or 1):
                index = f"[{k}]" if length else ""
                leaves += struct_leaves(nested[element], f"{prefix}.{name}{index}", offset)
                offset += nested[element].glsl_size
        else:
            leaves.append((f"{prefix}.{name}", member_type, offset))
            offset += size(member_type)
    return leaves


def is_struct(annotation):
    return isinstance(annotation, type) and hasattr(annotation, "glsl_members")


def array(element, length):
    """The type of an array of `length` values of `element` (GLSL 4.1.9)."""
    return ArrayType(element, length)


def array_parts(type_name):
    """(element type name, length) of an array type name such as "vec3[4]", else None."""
    if type_name.endswith("]"):
        element, _, length = type_name[:-1].partition("[")
        return element, int(length)
    return None


def size(type_name):
    """Components of a GLSL type: a scalar 1, a vector N, matN N*N, T[n] n times T's."""
    parts = array_parts(type_name)
    if parts is not None:
        return size(parts[0]) * parts[1]
    return 1 if type_name in SCALAR_TYPES or type_name in SAMPLERS else TYPES[type_name].size


def is_integer(type_name):
    """True for the int, uint and bool types (and arrays of them): stored as int32 words (in attribute buffers
    and uniforms; a uint's bits). A sampler is too: its storage is the texture unit."""
    element = (array_parts(type_name) or (type_name,))[0]
    return element in SAMPLERS or component_type(element) in ("int", "uint", "bool")

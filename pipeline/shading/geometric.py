"""The geometric built-ins: dot, length, distance, normalize, cross, faceforward, reflect, refract.
Each vector form is one dialect function serving both modes (Python runs it, Numba compiles it), in
llvmpipe's operation order."""
from numba.core.errors import TypingError
from numba.extending import overload

from .llvmpipe_math import _fabs, _fdiv, _sqrt
from .numba_types import VEC_T, VecType, _is_num, _scalar_arg_check, _tname
from .scalar import _s_sign, sign
from .types import _ONE, _TWO, _ZERO, _Value, _Vec, _f32, _is_scalar, _pyname, float32, vec3


# llvmpipe sums dot products from the last component down (measured, see notes).
def _dot2(a, b): return a.y * b.y + a.x * b.x
def _dot3(a, b): return (a.z * b.z + a.y * b.y) + a.x * b.x
def _dot4(a, b): return ((a.w * b.w + a.z * b.z) + a.y * b.y) + a.x * b.x


_DOTS = {2: _dot2, 3: _dot3, 4: _dot4}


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
            got = ", ".join(_pyname(x) if isinstance(x, _Value) or _is_scalar(x) else type(x).__name__ for x in args)
            raise TypeError(f"{name}({got}): expects vectors")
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

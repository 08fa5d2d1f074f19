"""The matrix built-ins: transpose, determinant, inverse, matrixCompMult, outerProduct, in Mesa's operation order
(builtin_functions.cpp, measured exact; the matrix products themselves are operators, see
pipeline.shading.types and pipeline.shading.numba_types)."""
from numba.core.errors import TypingError
from numba.extending import overload

from .geometric import dot
from .llvmpipe_math import _fdiv
from .numba_types import MatType, VecType, _tname
from .types import _ONE, _Mat, _Value, _Vec, _pyname, mat2, mat3, mat4, vec4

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


def _outer2(c, r): return mat2(c * r.x, c * r.y)
def _outer3(c, r): return mat3(c * r.x, c * r.y, c * r.z)
def _outer4(c, r): return mat4(c * r.x, c * r.y, c * r.z, c * r.w)


_OUTER = {2: _outer2, 3: _outer3, 4: _outer4}


def outerProduct(c, r):
    """The matrix c * r^T: column j is c * r[j] (square matrices only: the dialect has no mat2x3)."""
    if not (isinstance(c, _Vec) and isinstance(r, _Vec) and c.size == r.size):
        raise TypeError(f"outerProduct({_pyname(c)}, {_pyname(r)}): expects two vectors of one size")
    return _OUTER[c.size](c, r)


@overload(outerProduct)
def _ov_outer(c, r):
    if not (isinstance(c, VecType) and isinstance(r, VecType) and c.n == r.n):
        raise TypingError(f"outerProduct({_tname(c)}, {_tname(r)}): expects two vectors of one size")
    return _OUTER[c.n]

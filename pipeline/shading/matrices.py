"""The matrix built-ins: transpose, determinant, inverse, matrixCompMult, outerProduct, in Mesa's operation order
(builtin_functions.cpp, measured exact; the matrix products themselves are operators, see
pipeline.shading.types and pipeline.shading.numba_types)."""
from numba.core.errors import TypingError
from numba.extending import overload

from .geometric import dot
from .numba_types import MatType, VecType, _tname
from .types import _Mat, _Value, _Vec, _pyname, mat2, mat3, mat4, vec4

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


# inverse(): builtin_functions.cpp _inverse_mat2/3/4 (the adjugate over the determinant, each element a true
# division), term for term; bit-exact with llvmpipe on 4,096 random matrices of each size (measured)
def _inverse2(m):
    det = m[0].x * m[1].y - m[1].x * m[0].y
    return mat2(m[1].y, -m[0].y, -m[1].x, m[0].x) / det


def _inverse3(m):
    a, b, c = m[0], m[1], m[2]
    f11_22_21_12 = b.y * c.z - c.y * b.z
    f10_22_20_12 = b.x * c.z - c.x * b.z
    f10_21_20_11 = b.x * c.y - c.x * b.y
    adjugate = mat3(f11_22_21_12, -(a.y * c.z - c.y * a.z), a.y * b.z - b.y * a.z,
                    -f10_22_20_12, a.x * c.z - c.x * a.z, -(a.x * b.z - b.x * a.z),
                    f10_21_20_11, -(a.x * c.y - c.x * a.y), a.x * b.y - b.x * a.y)
    return adjugate / ((a.x * f11_22_21_12 - a.y * f10_22_20_12) + a.z * f10_21_20_11)


def _inverse4(m):
    a, b, c, d = m[0], m[1], m[2], m[3]
    s00, s01, s02 = c.z * d.w - d.z * c.w, c.y * d.w - d.y * c.w, c.y * d.z - d.y * c.z
    s03, s04, s05 = c.x * d.w - d.x * c.w, c.x * d.z - d.x * c.z, c.x * d.y - d.x * c.y
    s06, s07, s08 = b.z * d.w - d.z * b.w, b.y * d.w - d.y * b.w, b.y * d.z - d.y * b.z
    s09, s10, s12 = b.x * d.w - d.x * b.w, b.x * d.z - d.x * b.z, b.x * d.y - d.x * b.y
    s13, s14, s15 = b.z * c.w - c.z * b.w, b.y * c.w - c.y * b.w, b.y * c.z - c.y * b.z
    s16, s17, s18 = b.x * c.w - c.x * b.w, b.x * c.z - c.x * b.z, b.x * c.y - c.x * b.y
    x0 = (b.y * s00 - b.z * s01) + b.w * s02
    x1 = -((b.x * s00 - b.z * s03) + b.w * s04)
    x2 = (b.x * s01 - b.y * s03) + b.w * s05
    x3 = -((b.x * s02 - b.y * s04) + b.z * s05)
    adjugate = mat4(
        x0, -((a.y * s00 - a.z * s01) + a.w * s02), (a.y * s06 - a.z * s07) + a.w * s08,
        -((a.y * s13 - a.z * s14) + a.w * s15),
        x1, (a.x * s00 - a.z * s03) + a.w * s04, -((a.x * s06 - a.z * s09) + a.w * s10),
        (a.x * s13 - a.z * s16) + a.w * s17,
        x2, -((a.x * s01 - a.y * s03) + a.w * s05), (a.x * s07 - a.y * s09) + a.w * s12,   # Mesa's SubFactor11 is s07
        -((a.x * s14 - a.y * s16) + a.w * s18),
        x3, (a.x * s02 - a.y * s04) + a.z * s05, -((a.x * s08 - a.y * s10) + a.z * s12),
        (a.x * s15 - a.y * s17) + a.z * s18)
    return adjugate / (a.x * x0 + (a.y * x1 + (a.z * x2 + a.w * x3)))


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

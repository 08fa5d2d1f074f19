"""The built-ins that see a float's bits (GLSL 3.30 section 8.3), on scalars and vectors: floatBitsToInt,
floatBitsToUint, intBitsToFloat, uintBitsToFloat. Each vector form applies shading/integer.py's scalar one to
each component, from one plain-Python function per vector size that Numba compiles unchanged."""
from numba.core.errors import TypingError
from numba.extending import overload, register_jitable

from . import integer
from .numba_types import IntVecType, VecType, _tname
from .relational import _per_size
from .types import _IntVec, _Vec, _pyname, ivec2, ivec3, ivec4, uvec2, uvec3, uvec4


@register_jitable
def _uint_bits(value):
    return integer.uint_wrap(integer.floatBitsToInt(value))


def _make(name, scalar, argument, result, doc):
    """`name`: `scalar` on a scalar; on a vector of the `argument` family, the `result` family of its size."""
    implementations = _per_size(name, "v", result, "scalar(v.{c})", scalar=scalar, ivec2=ivec2, ivec3=ivec3,
                                ivec4=ivec4, uvec2=uvec2, uvec3=uvec3, uvec4=uvec4)
    vector_class, vector_type = {"vec": (_Vec, VecType), "ivec": (_IntVec, IntVecType),
                                 "uvec": (_IntVec, IntVecType)}[argument]

    def function(v):
        if isinstance(v, vector_class) and v.glsl_name.startswith(argument):
            return implementations[v.size](v)
        if isinstance(v, (_Vec, _IntVec)):
            raise TypeError(f"{name}({_pyname(v)}): expects a scalar or a {argument}N")
        return scalar(v)

    @overload(function)
    def _overload(v):
        if isinstance(v, vector_type) and v.name.startswith(argument):
            return implementations[v.n]
        if isinstance(v, (VecType, IntVecType)):
            raise TypingError(f"{name}({_tname(v)}): expects a scalar or a {argument}N")
        return lambda v: scalar(v)

    function.__name__ = function.__qualname__ = name
    function.__doc__ = doc
    return function


floatBitsToInt = _make("floatBitsToInt", integer.floatBitsToInt, "vec", "ivec",
                       "The bits of a float (or of each component of a vecN) as an int (an ivecN).")
floatBitsToUint = _make("floatBitsToUint", _uint_bits, "vec", "uvec",
                        "The bits of a float (or of each component of a vecN) as a uint (a uvecN).")
intBitsToFloat = _make("intBitsToFloat", integer.intBitsToFloat, "ivec", "vec",
                       "The float whose bits are the int's (each component of an ivecN: a vecN).")
uintBitsToFloat = _make("uintBitsToFloat", integer.intBitsToFloat, "uvec", "vec",
                        "The float whose bits are the uint's (each component of a uvecN: a vecN).")

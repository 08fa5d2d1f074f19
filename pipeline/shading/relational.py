"""The vector relational built-ins (GLSL 3.30 section 8.6): lessThan, lessThanEqual, greaterThan,
greaterThanEqual, equal, notEqual compare two vectors (vec, ivec or uvec) component by component into a bvec; any, all and
not_ (GLSL's `not`, a Python keyword) read or invert one; isnan and isinf of a vector give one, and
mix(x, y, bvec) selects by one. The compares are llvmpipe's: ordered (false when
either is NaN), except notEqual, which is unordered (true for NaN). Each is a plain-Python function
compiled unchanged by Numba, per vector size."""
import builtins
import operator

from numba.core.errors import TypingError
from numba.extending import overload

from . import integer, scalar
from .componentwise import _dual
from .numba_types import BVecType, IntVecType, VecType, _tname
from .types import _BVec, _IntVec, _Vec, _pyname, bvec2, bvec3, bvec4, vec2, vec3, vec4

_COMPARES = {"lessThan": operator.lt, "lessThanEqual": operator.le, "greaterThan": operator.gt,
             "greaterThanEqual": operator.ge, "equal": operator.eq, "notEqual": operator.ne}
_SYMBOLS = {"lessThan": "<", "lessThanEqual": "<=", "greaterThan": ">", "greaterThanEqual": ">=", "equal": "==",
            "notEqual": "!="}


def _per_size(name, parameters, result, component, **names):
    """{2: f2, 3: f3, 4: f4}: `def fN(parameters): return resultN(component(x), component(y), ...)`, written out
    per vector size (so that Numba compiles plain code), each its own Numba implementation."""
    implementations = {}
    for n in (2, 3, 4):
        parts = ", ".join(component.format(c=c) for c in "xyzw"[:n])
        namespace = {"bvec2": bvec2, "bvec3": bvec3, "bvec4": bvec4, "vec2": vec2, "vec3": vec3, "vec4": vec4,
                     **names}
        exec(f"def {name}{n}({parameters}):\n    return {result}{n}({parts})\n", namespace)
        implementations[n] = _dual(namespace[f"{name}{n}"])
    return implementations


def _make_compare(name):
    implementations = _per_size(name, "a, b", "bvec", f"a.{{c}} {_SYMBOLS[name]} b.{{c}}")
    allows_bools = name in ("equal", "notEqual")

    def compare(a, b):
        kinds = (_Vec, _IntVec, _BVec) if allows_bools else (_Vec, _IntVec)
        if not (isinstance(a, kinds) and isinstance(b, kinds) and type(a) is type(b)):
            raise TypeError(f"{name}({_pyname(a)}, {_pyname(b)}): expects two vectors of one type")
        return implementations[a.size](a, b)

    @overload(compare)
    def _overload(a, b):
        kinds = (VecType, IntVecType, BVecType) if allows_bools else (VecType, IntVecType)
        if not (isinstance(a, kinds) and isinstance(b, kinds) and a == b):
            raise TypingError(f"{name}({_tname(a)}, {_tname(b)}): expects two vectors of one type")
        return implementations[a.n]

    compare.__name__ = compare.__qualname__ = name
    compare.__doc__ = f"GLSL {name}(): the bvec of a {_SYMBOLS[name]} b, component by component."
    return compare


lessThan, lessThanEqual, greaterThan, greaterThanEqual, equal, notEqual = (_make_compare(n) for n in _COMPARES)


def _any2(v): return v.x or v.y
def _any3(v): return v.x or v.y or v.z
def _any4(v): return v.x or v.y or v.z or v.w
def _all2(v): return v.x and v.y
def _all3(v): return v.x and v.y and v.z
def _all4(v): return v.x and v.y and v.z and v.w
def _not2(v): return bvec2(not v.x, not v.y)
def _not3(v): return bvec3(not v.x, not v.y, not v.z)
def _not4(v): return bvec4(not v.x, not v.y, not v.z, not v.w)


_ANY = {2: _dual(_any2), 3: _dual(_any3), 4: _dual(_any4)}
_ALL = {2: _dual(_all2), 3: _dual(_all3), 4: _dual(_all4)}
_NOT = {2: _dual(_not2), 3: _dual(_not3), 4: _dual(_not4)}


def any(v):
    """GLSL any(bvec): true if a component is. (Any other argument: Python's any, for CPU code in a file that
    star-imports the dialect.)"""
    return _ANY[v.size](v) if isinstance(v, _BVec) else builtins.any(v)


def all(v):
    """GLSL all(bvec): true if every component is. (Any other argument: Python's all.)"""
    return _ALL[v.size](v) if isinstance(v, _BVec) else builtins.all(v)


def not_(v):
    """GLSL not(bvec) (`not` is a Python keyword): each component inverted."""
    if not isinstance(v, _BVec):
        raise TypeError(f"not_({_pyname(v)}): expects a bvec (for a bool, write `not x`)")
    return _NOT[v.size](v)


def _bvec_overload(name, table):
    def _overload(v):
        if not isinstance(v, BVecType):
            raise TypingError(f"{name}({_tname(v)}): expects a bvec")
        return table[v.n]
    return _overload


overload(any)(_bvec_overload("any", _ANY))
overload(all)(_bvec_overload("all", _ALL))
overload(not_)(_bvec_overload("not_", _NOT))


# --- built-ins that give or take a bvec: isnan and isinf of vectors, mix with a bvec (GLSL 3.30 8.3) ---

def _componentwise_bool(name, scalar):
    implementations = _per_size(name, "v", "bvec", "scalar(v.{c})", scalar=scalar)

    def function(v):
        return implementations[v.size](v) if isinstance(v, _Vec) else scalar(v)

    @overload(function)
    def _overload(v):
        if isinstance(v, VecType):
            return implementations[v.n]
        return lambda v: scalar(v)

    function.__name__ = function.__qualname__ = name
    function.__doc__ = f"GLSL {name}(): a bool, or a bvec of one per component."
    return function


_SELECT = _per_size("select", "x, y, a", "vec", "y.{c} if a.{c} else x.{c}")


def _with_bvec_mix(mix):
    """GLSL mix(x, y, bvec): y's components where a is true, x's elsewhere (no arithmetic); any other third
    argument: the arithmetic mix."""
    def function(x, y, a):
        if isinstance(a, _BVec):
            if not (isinstance(x, _Vec) and type(x) is type(y) and x.size == a.size):
                raise TypeError(f"mix({_pyname(x)}, {_pyname(y)}, {_pyname(a)}): expects two vectors of a's size")
            return _SELECT[a.size](x, y, a)
        return mix(x, y, a)

    @overload(function)
    def _overload(x, y, a):
        if isinstance(a, BVecType):
            if not (isinstance(x, VecType) and x == y and x.n == a.n):
                raise TypingError(f"mix({_tname(x)}, {_tname(y)}, {_tname(a)}): expects two vectors of a's size")
            return _SELECT[a.n]
        return lambda x, y, a: mix(x, y, a)

    function.__name__ = function.__qualname__ = "mix"
    function.__doc__ = mix.__doc__
    return function


isnan = _componentwise_bool("isnan", integer.isnan)
isinf = _componentwise_bool("isinf", integer.isinf)
mix = _with_bvec_mix(scalar.mix)

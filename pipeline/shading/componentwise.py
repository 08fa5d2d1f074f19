"""How a built-in works in both modes from one definition: a scalar function written in plain
Python on float32 is registered, unchanged, as its own Numba implementation (_dual), and
_componentwise wraps it into the public built-in that maps it over vector components in Python and
generates the matching Numba implementation per argument types."""
import inspect

import numpy as np
from numba.core import types
from numba.core.errors import TypingError
from numba.extending import overload

from .numba_types import IntVecType, MatType, VecType, _is_num, _tname
from .types import _VECS, _IntVec, _Mat, _Vec, _f32, _is_scalar, _pyname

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


_gen_cache = {}


def _is_int(x):
    return isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_))


def _integer_map(integer, args):
    """The int version of a built-in on ints, ivecs or uvecs (with scalars broadcast), in Python."""
    vector = next((a for a in args if isinstance(a, _IntVec)), None)
    if vector is None:
        return integer(*args)
    columns = [a._c if isinstance(a, _IntVec) else (a,) * vector.size for a in args]
    return vector._make(integer(*xs) for xs in zip(*columns))


def _on_integers(integer, args):
    return integer is not None and all(_is_int(a) or isinstance(a, _IntVec) for a in args)


def _integer_impl(integer, argtys):
    """The Numba implementation of a built-in's int version over ints and integer vectors."""
    params = [f"a{k}" for k in range(len(argtys))]
    vector = next((t for t in argtys if isinstance(t, IntVecType)), None)
    if vector is None:
        body = f"INTEGER({', '.join(params)})"
    else:
        parts = [f"INTEGER({', '.join(f'{p}.{c}' if isinstance(t, IntVecType) else p for p, t in zip(params, argtys))})"
                 for c in _COMP[:vector.n]]
        body = f"VECTOR({', '.join(parts)})"
    namespace = {"INTEGER": integer, "VECTOR": vector.pycls if vector is not None else None}
    exec(f"def impl({', '.join(params)}):\n    return {body}\n", namespace)
    return namespace["impl"]


def _gen_cw_impl(jf, argtys, name, integer=None):
    """Generate a Numba impl applying scalar njit function *jf* componentwise (or `integer`, the int
    version, when every argument is an int, an ivec or a uvec)."""
    if integer is not None and all(isinstance(t, (types.Integer, IntVecType)) for t in argtys):
        return _integer_impl(integer, argtys)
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
    params = ", ".join(inspect.signature(f).parameters)
    ns = {"f": f}
    exec(f"def ov({params}):\n    return f", ns)
    overload(f)(ns["ov"])
    return f


def _componentwise(name, sfunc, nargs, jfunc=None, integer=None):
    """Public built-in: Python dispatcher + one Numba overload. `integer` is the built-in's int version
    (GLSL's abs, sign, min, max and clamp have one), used when every argument is an int."""
    jf = jfunc if jfunc is not None else _dual(sfunc)

    if nargs == 1:
        def pyfn(x):
            if _on_integers(integer, (x,)):
                return _integer_map(integer, (x,))
            if isinstance(x, _Vec):
                return x._make(sfunc(c) for c in x._c)
            if isinstance(x, _Mat):
                raise TypeError(f"{name}({x.glsl_name}): matrix not supported")
            return sfunc(_f32(x))

        @overload(pyfn)
        def _ov(a0):
            return _gen_cw_impl(jf, (a0,), name, integer)
    elif nargs == 2:
        def pyfn(x, y):
            return _integer_map(integer, (x, y)) if _on_integers(integer, (x, y)) else _py_map(sfunc, (x, y), name)

        @overload(pyfn)
        def _ov(a0, a1):
            return _gen_cw_impl(jf, (a0, a1), name, integer)
    else:
        def pyfn(x, y, z):
            return _integer_map(integer, (x, y, z)) if _on_integers(integer, (x, y, z)) else \
                _py_map(sfunc, (x, y, z), name)

        @overload(pyfn)
        def _ov(a0, a1, a2):
            return _gen_cw_impl(jf, (a0, a1, a2), name, integer)
    pyfn.__name__ = pyfn.__qualname__ = name
    pyfn.__doc__ = f"GLSL {name}, componentwise on vectors, float32."
    pyfn._scalar = sfunc
    pyfn._jscalar = jf
    return pyfn


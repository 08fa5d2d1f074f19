"""The dialect's value types (pipeline.shading.types): attributes, constructors, swizzles and the errors of
wrong sizes, in Python and compiled."""
import numba
import numpy as np
import pytest

import pipeline.glsl as G
from pipeline.glsl import *   # noqa: F401,F403
from pipeline.shading import storage
from pipeline.shading.types import TYPES, component_type, is_integer, size, vector_size, vector_type


def test_type_attributes():
    assert [t.size for t in (vec2, vec3, vec4, mat2, mat3, mat4)] == [2, 3, 4, 4, 9, 16]
    assert vec3.glsl_name == "vec3" and mat4.glsl_name == "mat4"
    assert TYPES["vec3"] is vec3 and TYPES["float"] is np.float32
    assert [size(t) for t in ("float", "int", "bool", "vec2", "vec4", "mat3", "mat4")] == [1, 1, 1, 2, 4, 9, 16]
    assert is_integer("int") and is_integer("bool") and not is_integer("float") and not is_integer("vec3")
    assert is_integer("uint") and is_integer("uvec3") and is_integer("ivec2[4]") and is_integer("bvec2")
    assert [component_type(t) for t in ("ivec3", "uvec2", "bvec4", "vec2", "mat3", "uint")] == \
        ["int", "uint", "bool", "float", "float", "uint"]
    assert vector_type("uint", 3) == "uvec3" and vector_type("int", 1) == "int" and vector_size("ivec4") == 4
    for t in TYPES:   # the loaders and storers generated kernels import by name (integer varyings: their bits)
        assert callable(getattr(storage, f"load_{t}")), t
        if component_type(t) == "float":
            assert callable(getattr(storage, f"store_{t}")), t
    for name in G.__all__:
        assert hasattr(G, name), name


def test_constructors_python():
    assert vec3(2) == vec3(2.0, 2.0, 2.0)
    v4 = vec4(vec3(1, 2, 3), 4)
    assert v4 == vec4(1, 2, 3, 4)
    assert vec4(vec2(1, 2), vec2(3, 4)) == v4
    assert vec4(1, vec3(2, 3, 4)) == v4
    assert vec3(vec2(1, 2), 3) == vec3(1, 2, 3)
    assert vec3(v4) == vec3(1, 2, 3) and vec2(vec3(1, 2, 3)) == vec2(1, 2)
    assert vec3(vec2(1, 2), vec2(3, 9)) == vec3(1, 2, 3)      # last arg partly used
    assert all(type(c) is np.float32 for c in vec3(1, 2.5, np.float64(3)))
    m = mat3(2)
    assert m[0] == vec3(2, 0, 0) and m[2] == vec3(0, 0, 2)
    m4 = mat4(*range(16))
    assert m4[1] == vec4(4, 5, 6, 7)
    assert mat3(m4)[2] == vec3(8, 9, 10)
    assert mat4(mat2(1, 2, 3, 4))[3] == vec4(0, 0, 0, 1)
    assert mat2(vec2(1, 2), vec2(3, 4))[1] == vec2(3, 4)


def test_swizzles_python():
    v = vec4(1, 2, 3, 4)
    assert v.x == 1 and v.w == 4 and v.r == 1 and v.q == 4 and v.t == 2
    assert v.zyx == vec3(3, 2, 1) and v.xxyy == vec4(1, 1, 2, 2) and v.rgb == vec3(1, 2, 3)
    assert v[2] == 3 and len(v) == 4 and list(v) == [1, 2, 3, 4]
    with pytest.raises(AttributeError):
        vec2(1, 2).z
    with pytest.raises(AttributeError):
        v.xr            # mixed sets
    with pytest.raises(AttributeError):
        v.x = 3
    assert repr(vec2(1, 2)) == "vec2(1.0, 2.0)"


def test_errors_python():
    with pytest.raises(TypeError, match="vec3"):
        vec3(1, 2)
    with pytest.raises(TypeError, match="needs 4"):
        vec4(vec2(1, 2), 3)
    with pytest.raises(TypeError, match="vec3 \\+ vec4: sizes differ"):
        vec3(1) + vec4(1)
    with pytest.raises(TypeError, match="sizes differ"):
        mat3(1) * vec4(1)
    with pytest.raises(TypeError, match="sizes differ"):
        dot(vec3(1), vec2(1))
    with pytest.raises(TypeError):
        cross(vec4(1), vec4(1))


def test_swizzle_and_index_compiled():
    @numba.njit
    def f(v, i):
        return v.zyx, v.xxyy, v.rgb, v.s, v[i], v.wzyx.w, mat3(2.0)[i].x
    r = f(vec4(1, 2, 3, 4), 2)
    assert r[0] == vec3(3, 2, 1) and r[1] == vec4(1, 1, 2, 2) and r[2] == vec3(1, 2, 3)
    assert r[3] == 1 and r[4] == 3 and r[5] == 1 and r[6] == 0


def test_compiled_stays_float32():
    @numba.njit
    def f(v):
        return v * 0.5 + 1, dot(v, v), clamp(v.x, 0, 1), mix(v, v, 0.3)
    f(vec3(1, 2, 3))
    rt = f.nopython_signatures[0].return_type.types
    assert rt[1] == numba.float32 and rt[2] == numba.float32 and str(rt[0]) == "vec3"


def test_errors_compiled():
    from numba.core.errors import TypingError

    def add34(a, b):
        return a + b
    with pytest.raises(TypingError, match="vec3 \\+ vec4: sizes differ"):
        numba.njit(add34)(vec3(1), vec4(1))

    def bad_ctor(a):
        return vec4(a, 1.0)
    with pytest.raises(TypingError, match="vec4"):
        numba.njit(bad_ctor)(vec2(1, 2))

    def bad_dot(a, b):
        return dot(a, b)
    with pytest.raises(TypingError, match="sizes differ"):
        numba.njit(bad_dot)(vec2(1), vec3(1))

"""Loading and storing dialect values in flat float32 / int32 arrays (pipeline.shading.storage), both modes."""
import numba
import numpy as np

from pipeline.glsl import *   # noqa: F401,F403
from pipeline.shading.storage import (load_float, load_int, load_mat2, load_mat3, load_mat4, load_vec2, load_vec3,
                                      load_vec4, store_float, store_int, store_mat4, store_vec2, store_vec3,
                                      store_vec4)
from tests.unit.shading.helpers import bits


def test_loaders_storers_both_modes():
    a = np.arange(40, dtype=np.float32)
    ia = np.arange(4, dtype=np.int32)

    def body(a, ia, out):
        v = load_vec3(a, 1)
        w = load_vec4(a, 4) + vec4(load_vec2(a, 0), load_float(a, 2), 1.0)
        m = load_mat4(a, 8)
        n = load_mat3(a, 24)
        k = load_mat2(a, 33)
        store_vec3(out, 0, v + n * v)
        store_vec4(out, 3, m * w)
        store_vec2(out, 7, k * v.xy)
        store_float(out, 9, dot(v, v))
        store_int(ia, 0, load_int(ia, 3) + 1)
        store_mat4(out, 10, m)
    o1 = np.zeros(26, np.float32); o2 = np.zeros(26, np.float32)
    i1, i2 = ia.copy(), ia.copy()
    body(a, i1, o1)
    numba.njit(body)(a, i2, o2)
    assert (bits(o1) == bits(o2)).all() and (i1 == i2).all() and i1[0] == 4
    assert o1[0] == 1 + (24 * 1 + 27 * 2 + 30 * 3)
    assert (o1[10:26] == a[8:24]).all()

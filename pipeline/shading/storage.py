"""Kernel plumbing, not part of the dialect: reading and writing dialect values in flat float32 (and
int32) arrays, as the generated vertex and fragment loops do (they import these by name). Each works
in both modes."""
import numpy as np

# imported for their Numba registrations: a kernel importing only this module still has every built-in
from . import geometric, matrices, scalar  # noqa: F401
from .componentwise import _dual
from .integer import floatBitsToInt, intBitsToFloat, uint_wrap
from .types import (bvec2, bvec3, bvec4, float32, ivec2, ivec3, ivec4, mat2, mat3, mat4, uvec2, uvec3, uvec4, vec2,
                    vec3, vec4)

__all__ = ["load_float", "load_int", "load_uint", "load_int_bits", "load_vec2", "load_vec3", "load_vec4", "load_ivec2",
           "load_ivec3", "load_ivec4", "load_uvec2", "load_uvec3", "load_uvec4", "load_bvec2", "load_bvec3",
           "load_bvec4", "load_mat2", "load_mat3", "load_mat4", "store_float", "store_int", "store_int_bits",
           "store_vec2", "store_vec3", "store_vec4", "store_mat2", "store_mat3", "store_mat4"]


def load_float(a, i): return float32(a[i])
def load_int(a, i): return np.int32(a[i])
def load_uint(a, i): return uint_wrap(a[i])                 # the int32 word's bits
def load_ivec2(a, i): return ivec2(a[i], a[i + 1])
def load_ivec3(a, i): return ivec3(a[i], a[i + 1], a[i + 2])
def load_ivec4(a, i): return ivec4(a[i], a[i + 1], a[i + 2], a[i + 3])
def load_uvec2(a, i): return uvec2(a[i], a[i + 1])
def load_uvec3(a, i): return uvec3(a[i], a[i + 1], a[i + 2])
def load_uvec4(a, i): return uvec4(a[i], a[i + 1], a[i + 2], a[i + 3])
def load_bvec2(a, i): return bvec2(a[i], a[i + 1])          # a word != 0 is true
def load_bvec3(a, i): return bvec3(a[i], a[i + 1], a[i + 2])
def load_bvec4(a, i): return bvec4(a[i], a[i + 1], a[i + 2], a[i + 3])
def load_int_bits(a, i): return floatBitsToInt(a[i])       # an int member of a struct uniform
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


def store_int_bits(a, i, x):     # a flat int varying, carried in the float32 varyings as its bits
    a[i] = intBitsToFloat(x)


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


for _name in __all__:
    _dual(globals()[_name])

"""The GLSL-like shader dialect, the one import a shader module needs: `from pipeline.glsl import *`.

It gives float32 and uint, the value types vec2-4, ivec2-4, uvec2-4, bvec2-4 and mat2-4 (swizzles,
constructors and operators as in GLSL), array(T, N) and @struct, the built-in functions, the interpolation
qualifiers flat / smooth / noperspective for varyings, and discard(). Every name works in two modes with
bit-identical float32 results: plain Python (debug mode) and Numba nopython mode, where the types are
structs lowered straight to LLVM IR and each built-in is compiled from the very same dialect function the
Python mode runs (so operation order cannot diverge). The arithmetic follows Mesa 22.3 llvmpipe as
measured in notes/glsl-arithmetic.md. The implementation lives in pipeline.shading (see its
docstring); kernel plumbing such as load_* / store_* is in pipeline.shading.storage, not here.

The built-ins shadow Python's abs, min, max, round, pow, any and all in a module that star-imports this one
(any and all still take Python iterables).
"""
from .shading.bits import floatBitsToInt, floatBitsToUint, intBitsToFloat, uintBitsToFloat
from .shading.derivatives import dFdx, dFdy, fwidth
from .shading.geometric import cross, distance, dot, faceforward, length, normalize, reflect, refract
from .shading.matrices import determinant, inverse, matrixCompMult, outerProduct, transpose
from .shading.qualifiers import discard, flat, noperspective, smooth
from .shading.relational import (all, any, equal, greaterThan, greaterThanEqual, isinf, isnan, lessThan,
                                 lessThanEqual, mix, not_, notEqual)
from .shading.scalar import (abs, acos, acosh, asin, asinh, atan, atanh, ceil, clamp, cos, cosh, degrees, exp, exp2,
                             floor, fma, fract, inversesqrt, log, log2, max, min, mod, modf, pow, radians, round,
                             roundEven, sign, sin, sinh, smoothstep, sqrt, step, tan, tanh, trunc)
from .shading.textures import (texelFetch, texelFetchOffset, texture, textureGrad, textureGradOffset, textureLod,
                               textureLodOffset, textureOffset, textureProj, textureProjGrad, textureProjGradOffset,
                               textureProjLod, textureProjLodOffset, textureProjOffset, textureSize)
from .shading.types import (SAMPLER_TYPES, array, bvec2, bvec3, bvec4, float32, ivec2, ivec3, ivec4, mat2, mat3, mat4, struct, uint,
                            uvec2, uvec3, uvec4, vec2, vec3, vec4)

(sampler2D, isampler2D, usampler2D, samplerCube, sampler2DArray, sampler3D, sampler2DShadow, sampler2DMS, isampler2DMS,
 usampler2DMS) = (SAMPLER_TYPES[name] for name in ("sampler2D", "isampler2D", "usampler2D", "samplerCube",
                                                   "sampler2DArray", "sampler3D", "sampler2DShadow", "sampler2DMS",
                                                   "isampler2DMS", "usampler2DMS"))

__all__ = [
    # types
    "float32", "uint", "vec2", "vec3", "vec4", "ivec2", "ivec3", "ivec4", "uvec2", "uvec3", "uvec4", "bvec2", "bvec3",
    "bvec4", "mat2", "mat3", "mat4", "array", "struct",
    # angle and trigonometry
    "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh",
    "atanh",
    # exponential
    "pow", "exp", "log", "exp2", "log2", "sqrt", "inversesqrt",
    # common
    "abs", "sign", "floor", "ceil", "trunc", "round", "roundEven", "fract",
    "mod", "modf", "min", "max", "clamp", "mix", "step", "smoothstep", "fma",
    "isnan", "isinf", "floatBitsToInt", "floatBitsToUint", "intBitsToFloat", "uintBitsToFloat",
    # geometric
    "length", "distance", "dot", "cross", "normalize", "faceforward", "reflect", "refract",
    # vector relational
    "lessThan", "lessThanEqual", "greaterThan", "greaterThanEqual", "equal", "notEqual", "any", "all", "not_",
    # matrices
    "transpose", "determinant", "inverse", "matrixCompMult", "outerProduct",
    # derivatives (fragment shaders)
    "dFdx", "dFdy", "fwidth",
    # samplers and texture lookup
    "sampler2D", "isampler2D", "usampler2D", "samplerCube", "sampler2DArray", "sampler3D", "sampler2DShadow",
    "sampler2DMS", "isampler2DMS", "usampler2DMS", "textureSize", "texelFetch", "texelFetchOffset", "texture", "textureOffset", "textureLod", "textureLodOffset",
    "textureProj", "textureProjOffset", "textureProjLod", "textureProjLodOffset", "textureGrad", "textureGradOffset",
    "textureProjGrad", "textureProjGradOffset",
    # interpolation qualifiers and discard
    "smooth", "flat", "noperspective", "discard",
]

"""The shader dialect's implementation; shaders import its public face, pipeline.glsl.

types          the value types (vecN, ivecN, uvecN, bvecN, matN, uint) in plain Python, float32, and
               the type facts (TYPES, component_type, vector_type, size, is_integer)
numba_types    the same types in Numba: typing, data models, boxing, constructors, swizzles,
               indexing and operators lowered to LLVM IR
integer        GLSL's int and uint arithmetic and conversions as llvmpipe computes them
bits           floatBitsToInt, floatBitsToUint, intBitsToFloat, uintBitsToFloat
relational     lessThan ... notEqual, any, all, not_, isnan/isinf of vectors, mix with a bvec
componentwise  one plain-Python float32 function as a built-in of both modes, mapped over vectors
llvmpipe_math  llvmpipe's float32 arithmetic, ported: primitives, fused multiply-add, DAZ, and the
               exp2 / log2 / pow / sin / cos / asin / atan polynomials
scalar         the scalar built-ins (radians ... smoothstep, sqrt, the transcendentals, fma)
geometric      dot, length, distance, normalize, cross, faceforward, reflect, refract
matrices       transpose, determinant, inverse, matrixCompMult
qualifiers     flat / smooth / noperspective and discard
textures       texture, textureProj, textureLod, textureGrad, texelFetch, textureSize (pipeline.sampling's)
derivatives    dFdx, dFdy, fwidth (computed over quads by compiler/quads.py)
storage        kernel plumbing, not dialect: load_* / store_* of values in flat arrays
"""

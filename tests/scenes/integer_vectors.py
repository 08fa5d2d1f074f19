"""uint, ivec2-4 and uvec2-4: a uint and an ivec2 attribute, flat uint, ivec2 and uvec3 varyings, uint, ivec3,
uvec2, bvec3 and ivec2-array uniforms, and in the fragment shader a hash over uvec components (wrapping
multiplications, logical shifts), ivec // and % with negative operands and zero divisors, vector shifts by
vectors and scalars, ~ & | ^, swizzle and component writes, int(x) and uint(x) of out-of-range floats, the bits
of vectors (floatBitsToUint, intBitsToFloat, uintBitsToFloat), int(x) of a large uint, lessThan and equal on integer vectors, abs, sign,
min, max and clamp on them, modf, and an ivec converted to a vec in arithmetic. Every output byte is a whole
number over 255, so every bit shows. Drawn through its hand-written GLSL twin (below) and, by
tests/conformance/test_translation.py, through the translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec2, in_id: uint, in_cell: ivec2, *, u_seed: uint,
           u_offset: ivec3) -> {"v_id": flat(uint), "v_cell": flat(ivec2), "v_key": flat(uvec3), "v_uv": vec2}:
    key = uvec3(in_id, in_id * 2654435761, u_seed) ^ uvec3(in_cell.xyx + u_offset)
    key.z = key.z >> in_id % 7
    return vec4(in_pos, 0.0, 1.0), in_id + 1, in_cell * -3 + u_offset.yz, key, in_pos * 0.5 + 0.5


def bytes_of(v: uvec4) -> vec4:
    return vec4(v & 255) / 255.0


def fragment(v_id: uint, v_cell: ivec2, v_key: uvec3, v_uv: vec2, gl_FragCoord: vec4, *, u_seed: uint,
             u_mask: uvec2, u_flags: bvec3, u_steps: array(ivec2, 2)) -> vec4:
    p = ivec2(gl_FragCoord.xy)
    h = uvec2(p) * uvec2(2246822519, 3266489917) + v_key.xy
    h ^= h >> uvec2(15, 13)
    h *= u_seed | 1
    signed = ivec3(p - 24, p.x * p.y - 500) // ivec3(p.y % 5 - 2, -3, v_cell.x) + ivec3(p, 7) % ivec3(-3, 0, 5)
    shifted = ivec2(h.yx) << ivec2(p.x % 33, 3) | (ivec2(-p.y, p.x) >> 2)
    q = ivec4(signed, ~shifted.x)
    q.yx = q.xy & ivec2(0xFF0, 0x0FF)
    for i in range(2):
        q[i + 2] = q[i + 2] ^ u_steps[i].x + u_steps[i].y
    whole_div = uvec2(v_id, v_key.z) // uvec2(p.x % 3, 2) + uvec2(7, 9) % uvec2(0, p.y % 4)
    odd = uvec2(vec2(v_uv.x * 6.0 - 3.0, v_uv.y * 6e9)) + uint(ivec2(vec2(v_uv.y * 5e9 - 2.5e9, -0.75)).x)
    fraction, whole = modf(vec2(v_uv.x * 9.0 - 4.5, v_uv.y * 100.0))
    bits = floatBitsToUint(vec2(fraction.x, whole.y)) ^ uvec2(floatBitsToInt(v_uv))
    back = intBitsToFloat(ivec2(0x3F800000) | ivec2(h & u_mask)) + uintBitsToFloat(uvec2(0x40000000) + (h >> 9))
    picked = ivec3(abs(signed.x), sign(signed.y), clamp(signed.z, -40, 40)) + min(q.xyz, ivec3(9)) - max(q.wzy, -9)
    less = lessThan(ivec2(q.xy), ivec2(p))
    same = equal(uvec2(h.x & 3, 2), uvec2(p.y & 3, u_mask.y & 3))
    scale = ivec2(picked.xy) * 0.25 + vec2(1.0)
    flags = (1 if any(less) else 0) + (2 if all(same) else 0) + (4 if u_flags.y else 0) + (8 if u_flags.z else 0)
    flags += int(v_id * 4000000000) >> 27 & 16
    red = bytes_of(uvec4(h, whole_div) ^ uvec4(q) ^ uvec4(odd, bits))
    green = bytes_of(uvec4(floatBitsToUint(back), floatBitsToUint(scale)) >> uvec4(0, 8, 16, 24))
    blue = float((picked.x ^ picked.y ^ picked.z) & 255) / 255.0
    return vec4(red.x * 0.5 + red.y * 0.5, green.z * 0.5 + green.w * 0.5, blue, float(flags) / 255.0) \
        + (red.zwzw + green.xyyx) * 0.0


VERTEX_GLSL = """#version 330
in vec2 in_pos;
in uint in_id;
in ivec2 in_cell;
uniform uint u_seed;
uniform ivec3 u_offset;
flat out uint v_id;
flat out ivec2 v_cell;
flat out uvec3 v_key;
out vec2 v_uv;
void main() {
    uvec3 key = uvec3(in_id, in_id * 2654435761u, u_seed) ^ uvec3(in_cell.xyx + u_offset);
    key.z = key.z >> in_id % 7u;
    gl_Position = vec4(in_pos, 0.0, 1.0);
    v_id = in_id + 1u;
    v_cell = in_cell * -3 + u_offset.yz;
    v_key = key;
    v_uv = in_pos * 0.5 + 0.5;
}
"""

FRAGMENT_GLSL = """#version 330
flat in uint v_id;
flat in ivec2 v_cell;
flat in uvec3 v_key;
in vec2 v_uv;
uniform uint u_seed;
uniform uvec2 u_mask;
uniform bvec3 u_flags;
uniform ivec2 u_steps[2];
out vec4 frag_color;
vec4 bytes_of(uvec4 v) {
    return vec4(v & 255u) / 255.0;
}
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uvec2 h = uvec2(p) * uvec2(2246822519u, 3266489917u) + v_key.xy;
    h ^= h >> uvec2(15u, 13u);
    h *= u_seed | 1u;
    ivec3 signed = ivec3(p - 24, p.x * p.y - 500) / ivec3(p.y % 5 - 2, -3, v_cell.x) + ivec3(p, 7) % ivec3(-3, 0, 5);
    ivec2 shifted = ivec2(h.yx) << ivec2(p.x % 33, 3) | (ivec2(-p.y, p.x) >> 2);
    ivec4 q = ivec4(signed, ~shifted.x);
    q.yx = q.xy & ivec2(0xFF0, 0x0FF);
    for (int i = 0; i < 2; i++) {
        q[i + 2] = q[i + 2] ^ u_steps[i].x + u_steps[i].y;
    }
    uvec2 whole_div = uvec2(v_id, v_key.z) / uvec2(uint(p.x % 3), 2u) + uvec2(7u, 9u) % uvec2(0u, uint(p.y % 4));
    uvec2 odd = uvec2(vec2(v_uv.x * 6.0 - 3.0, v_uv.y * 6e9)) + uint(ivec2(vec2(v_uv.y * 5e9 - 2.5e9, -0.75)).x);
    vec2 whole;
    vec2 fraction = modf(vec2(v_uv.x * 9.0 - 4.5, v_uv.y * 100.0), whole);
    uvec2 bits = floatBitsToUint(vec2(fraction.x, whole.y)) ^ uvec2(floatBitsToInt(v_uv));
    vec2 back = intBitsToFloat(ivec2(0x3F800000) | ivec2(h & u_mask)) + uintBitsToFloat(uvec2(0x40000000u) + (h >> 9u));
    ivec3 picked = ivec3(abs(signed.x), sign(signed.y), clamp(signed.z, -40, 40)) + min(q.xyz, ivec3(9)) - max(q.wzy, -9);
    bvec2 less = lessThan(ivec2(q.xy), ivec2(p));
    bvec2 same = equal(uvec2(h.x & 3u, 2u), uvec2(uint(p.y & 3), u_mask.y & 3u));
    vec2 scale = vec2(picked.xy) * 0.25 + vec2(1.0);
    int flags = (any(less) ? 1 : 0) + (all(same) ? 2 : 0) + (u_flags.y ? 4 : 0) + (u_flags.z ? 8 : 0);
    flags += int(v_id * 4000000000u) >> 27 & 16;
    vec4 red = bytes_of(uvec4(h, whole_div) ^ uvec4(q) ^ uvec4(odd, bits));
    vec4 green = bytes_of(uvec4(floatBitsToUint(back), floatBitsToUint(scale)) >> uvec4(0u, 8u, 16u, 24u));
    float blue = float((picked.x ^ picked.y ^ picked.z) & 255) / 255.0;
    frag_color = vec4(red.x * 0.5 + red.y * 0.5, green.z * 0.5 + green.w * 0.5, blue, float(flags) / 255.0)
        + (red.zwzw + green.xyyx) * 0.0;
}
"""


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    ids = np.array([3, 4000000000, 17, 3, 17, 2147483648], "u4")
    cells = np.array([(-5, 2), (7, -1), (0, 0), (-5, 2), (0, 0), (2147483647, -2147483648)], "i4")
    prog = program_pair(ctx, python=(vertex, fragment), glsl=(VERTEX_GLSL, FRAGMENT_GLSL))
    prog["u_seed"].value = 2654435769
    prog["u_offset"].value = (-7, 11, 1 << 30)
    prog["u_mask"].value = (0x7FFFFF, 0x3FF)
    prog["u_flags"].value = (False, True, True)
    prog["u_steps"].value = [(3, -9), (-100, 5)]
    ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos"), (ctx.buffer(ids.tobytes()), "u", "in_id"),
                            (ctx.buffer(cells.tobytes()), "2i", "in_cell")]).render()
    return fbo

"""bvecs and the vector relational built-ins: lessThan, lessThanEqual, greaterThanEqual, equal and notEqual
(of vecs and of bvecs), any, all, not_, isnan and isinf of vectors, mix with a bvec, bvec constructors from bools and from vectors (non-zero is true),
a bvec swizzle and a component write, and vec3(bvec) (true is 1.0). One Python source: OpenGL draws its
translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec2, in_v: vec3, in_w: vec3) -> {"v": vec3, "w": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_v, in_w


def fragment(v: vec3, w: vec3) -> vec4:
    below = lessThan(v, w)
    same_cell = equal(floor(v * 4.0), floor(w * 4.0))
    mask = bvec3(below.x, not_(same_cell).y, greaterThanEqual(v, w).z)
    mask.y = mask.y and v.y > 0.3
    c = vec3(mask) * 0.5 + vec3(notEqual(below, same_cell.zyx)) * 0.25 + vec3(bvec3(fract(v * 3.0) - 0.5)) * 0.125
    if any(same_cell):
        c += 0.0625
    if all(lessThanEqual(v, vec3(0.75))):
        c.z += 0.03125
    odd = sqrt(v - 0.3)                                   # NaN below 0.3
    c = mix(c, vec3(0.9, 0.1, 0.4), isnan(odd)) + vec3(isinf(1.0 / (w - 0.5))) * 0.01
    return vec4(c, 1.0 if any(bvec2(below.yz)) else 0.5)


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rows = np.array([(-1, -1, 0.1, 0.9, 0.4, 0.8, 0.2, 0.4), (1, -1, 0.9, 0.1, 0.5, 0.3, 0.7, 0.5),
                     (1, 1, 0.5, 0.6, 0.95, 0.5, 0.5, 0.1), (-1, 1, 0.3, 0.2, 0.0, 0.6, 0.9, 0.3)], "f4")
    prog = program_pair(ctx, python=(vertex, fragment))
    ctx.vertex_array(prog, [(ctx.buffer(rows[[0, 1, 2, 0, 2, 3]].tobytes()), "2f 3f 3f", "in_pos", "in_v",
                             "in_w")]).render()
    return fbo

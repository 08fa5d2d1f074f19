"""ctx.depth_clamp_range (notes/llvmpipe-depth-state.md section 4): GL_DEPTH_CLAMP with a depth range, so
triangles through the near and far planes are not clipped there, and each pixel's z is clamped to the
range's ends as llvmpipe computes them (translate_z -/+ scale_z in float32, not near and far). Each band has
a range of its own (inverted, collapsed, outside [0, 1] too) and draws random triangles crossing both planes
with the depth test on; the top band shows the bits of gl_FragCoord.z, which is not clamped. One Python
source: OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 72)
RANGES = [None, (0.0, 1.0), (0.25, 0.75), (0.75, 0.25), (0.5118, 0.9505), (0.5, 0.5), (-0.5, 1.5),
          (0.2, 0.2000001)]
BANDS = len(RANGES) + 1


def vertex(in_pos: vec4, in_color: vec3) -> {"v_color": vec3}:
    return in_pos, in_color


def fragment(v_color: vec3, gl_FragCoord: vec4, *, show_depth: bool) -> vec4:
    if show_depth:
        bits = floatBitsToUint(gl_FragCoord.z)
        return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                    float(bits & 255)) / 255.0
    return vec4(v_color, 1.0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.0, 0.0, 0.0, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    rng = np.random.default_rng(11)
    height = SIZE[1] // BANDS
    for band, clamp_range in enumerate(RANGES + [(0.3, 0.6)]):
        ctx.viewport = (0, band * height, SIZE[0], height)
        ctx.depth_clamp_range = clamp_range
        prog["show_depth"].value = band == len(RANGES)
        n = 8
        position = np.concatenate([rng.uniform(-1.2, 1.2, (n, 3, 2)), rng.uniform(-1.6, 1.6, (n, 3, 1)),
                                   rng.uniform(0.5, 1.5, (n, 3, 1))], axis=2)
        position[:, :, :3] *= position[:, :, 3:]
        colour = rng.uniform(0.1, 1.0, (n, 3, 3))
        vbo = ctx.buffer(np.concatenate([position, colour], axis=2).astype("f4").tobytes())
        ctx.vertex_array(prog, [(vbo, "4f 3f", "in_pos", "in_color")]).render()
    ctx.depth_clamp_range = None
    return fbo

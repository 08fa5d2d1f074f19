"""Alpha-blended particles (the library `particle` shader: soft round quads, ctx.blend_func =
DEFAULT_BLENDING), drawn back to front over a gradient: llvmpipe's 8-bit blending arithmetic over many
overlapping fragments. The benchmark's particle scene at a small size."""
import moderngl
import numpy as np

from benchmarks.scenes import particle_quads
from pipeline.tools.scene import library_program

from _scene_helpers import framebuffer

SIZE = (96, 64)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, clear=(0.05, 0.1, 0.2, 1.0))
    prog = library_program(ctx, "particle")
    rows = particle_quads(np.random.default_rng(2), 300, SIZE, 6.0)
    vao = ctx.vertex_array(prog, [(ctx.buffer(rows.tobytes()), "2f 2f 4f", "in_pos", "in_uv", "in_color")])
    ctx.enable(moderngl.BLEND)
    ctx.blend_func = moderngl.DEFAULT_BLENDING
    vao.render()
    ctx.disable(moderngl.BLEND)
    return fbo

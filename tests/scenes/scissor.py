"""The scissor test, as moderngl sets it and llvmpipe applies it: `fbo.scissor` (applied at once to the bound
framebuffer, and again at each use()), `ctx.scissor`, None turning it off, boxes reaching past the
framebuffer; clears inside the scissor box or the viewport given; a textured, derivative-taking shader whose
quads the box cuts (their lanes outside it are helpers, llvmpipe's scissor planes); depth writes only inside.
One Python source: OpenGL draws its translation."""
import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)


def vertex(in_pos: vec3, in_color: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 1.0), in_color


def fragment(v_color: vec3, gl_FragCoord: vec4) -> vec4:
    edge = fwidth(v_color.x * gl_FragCoord.x)          # a derivative: quads, helper lanes
    return vec4(v_color * (1.0 - min(edge, 0.9)), 1.0)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, clear=(0.1, 0.1, 0.1, 1.0))
    ctx.enable(moderngl.DEPTH_TEST)
    prog = program_pair(ctx, python=(vertex, fragment))
    triangle = np.array([(-0.9, -0.8, 0.2, 1, 0.3, 0.2), (0.95, -0.6, -0.3, 0.2, 1, 0.4),
                         (0.1, 0.95, 0.5, 0.3, 0.4, 1)], "f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(triangle.tobytes()), "3f 3f", "in_pos", "in_color")])
    fbo.scissor = (5, 7, 21, 17)                        # odd edges: quads cut in two
    fbo.clear(0.8, 0.2, 0.2, 1.0, depth=0.6)           # inside the box only
    vao.render()
    ctx.scissor = (30, -10, 100, 31)                    # past the framebuffer
    vao.render()
    fbo.clear(0.0, 0.5, 0.0, 1.0, viewport=(40, 30, 10, 10))   # the viewport given, whatever the scissor
    fbo.scissor = None
    fbo.clear(0.2, 0.2, 0.8, 1.0, viewport=(0, 40, 20, 8))
    fbo.scissor = (12, 20, 9, 40)
    other = ctx.simple_framebuffer((8, 8))
    other.scissor = (1, 1, 2, 2)
    other.use()                                         # another framebuffer's scissor, then ours back
    fbo.use()
    shifted = triangle.copy()
    shifted[:, 2] = -0.5                                # nearer: drawn over, in the strip only
    shifted[:, 3:] = shifted[:, 3:][::-1]
    ctx.vertex_array(prog, [(ctx.buffer(shifted.tobytes()), "3f 3f", "in_pos", "in_color")]).render()
    return fbo

"""Antialiasing, as the course's chapter shows it, four ways side by side on one picture (a wheel of thin
spokes and a tilted square, the edges aliasing makes stair-steps of):

* first: drawn at one sample per pixel, aliased;
* second: 4x MSAA, resolved by ctx.copy_framebuffer: each pixel the mean of its four samples (a box filter
  over the samples, as llvmpipe resolves);
* third: the same 4x samples resolved by a shader with a Gaussian filter: every sample of the 3x3 pixels
  around, read by texelFetch of a sampler2DMS, weighted by its distance from the pixel's centre;
* fourth: supersampled, drawn at twice the size each way, then filtered down with a 4x4 binomial kernel
  (1 3 3 1 each way, a Gaussian's approximation) read by texelFetch: more weight to the nearer samples.

One Python source: OpenGL draws its translation."""
import math

import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

PANEL = 48
SIZE = (4 * PANEL, PANEL)
# llvmpipe's 4x sample positions, from the pixel's lower-left corner
SAMPLE_X = (0.375, 0.875, 0.125, 0.625)
SAMPLE_Y = (0.125, 0.375, 0.625, 0.875)


def vertex(in_pos: vec2, in_color: vec3) -> {"v_color": vec3}:
    return vec4(in_pos, 0.0, 1.0), in_color


def fragment(v_color: vec3) -> vec4:
    return vec4(v_color, 1.0)


def quad_vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)


def copied(gl_FragCoord: vec4, *, image: sampler2D, origin: ivec2) -> vec4:
    return texelFetch(image, ivec2(gl_FragCoord.xy) - origin, 0)


def binomial(i: int) -> float:
    return 1.0 if i == 0 or i == 3 else 3.0


def gaussian(gl_FragCoord: vec4, *, image: sampler2D, origin: ivec2) -> vec4:
    """The 4x4 texels around this pixel's 2x2 in the supersampled image, weighted (1 3 3 1)^2 / 64."""
    corner = (ivec2(gl_FragCoord.xy) - origin) * 2 - ivec2(1, 1)
    last = textureSize(image, 0) - ivec2(1, 1)
    total = vec4(0.0)
    for j in range(4):
        for i in range(4):
            texel = texelFetch(image, clamp(corner + ivec2(i, j), ivec2(0, 0), last), 0)
            total = total + texel * (binomial(i) * binomial(j))
    return total / 64.0


def gaussian_resolve(gl_FragCoord: vec4, *, samples: sampler2DMS, origin: ivec2) -> vec4:
    """The samples of this pixel and its 8 neighbours, weighted exp(-d^2 / (2 sigma^2)), sigma half a pixel."""
    pixel = ivec2(gl_FragCoord.xy) - origin
    last = textureSize(samples) - ivec2(1, 1)
    total = vec4(0.0)
    weights = 0.0
    for dy in range(-1, 2):
        for dx in range(-1, 2):
            where = clamp(pixel + ivec2(dx, dy), ivec2(0, 0), last)
            for s in range(4):
                offset = vec2(float(dx) + SAMPLE_X[s] - 0.5, float(dy) + SAMPLE_Y[s] - 0.5)
                weight = exp(-2.0 * dot(offset, offset))
                total = total + texelFetch(samples, where, s) * weight
                weights = weights + weight
    return total / weights


def wheel():
    """Rows (x, y, r, g, b): 14 thin spokes around the centre, over a tilted square."""
    rows = []
    angle = math.radians(17)
    square = [(math.cos(angle + k * math.pi / 2) * 0.75, math.sin(angle + k * math.pi / 2) * 0.75) for k in range(4)]
    for a, b, c in ((0, 1, 2), (0, 2, 3)):
        rows += [(*square[k], 0.15, 0.3, 0.7) for k in (a, b, c)]
    for k in range(14):
        theta = 2 * math.pi * k / 14 + 0.1
        tip = (math.cos(theta) * 0.95, math.sin(theta) * 0.95)
        side = (-math.sin(theta) * 0.035, math.cos(theta) * 0.035)
        colour = (1.0, 0.5 + 0.5 * math.cos(theta), 0.2)
        rows += [(side[0], side[1], *colour), (-side[0], -side[1], *colour), (*tip, *colour)]
    return np.array(rows, "f4")


def _draw_wheel(ctx, prog):
    ctx.vertex_array(prog, [(ctx.buffer(wheel().tobytes()), "2f 3f", "in_pos", "in_color")]).render()


def _composite(ctx, out, image, shader, panel, name="image"):
    """The panel-th quarter of `out`, each pixel from `image` (the shader's sampler `name`) through `shader`."""
    out.use()
    out.viewport = (panel * PANEL, 0, PANEL, PANEL)
    prog = program_pair(ctx, python=(quad_vertex, shader))
    image.use(0)
    prog[name].value = 0
    prog["origin"].value = (panel * PANEL, 0)
    ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")]).render()


def render(ctx):
    background = (0.95, 0.95, 0.9, 1.0)
    prog = program_pair(ctx, python=(vertex, fragment))
    out = framebuffer(ctx, SIZE, clear=background)
    out.viewport = (0, 0, PANEL, PANEL)
    _draw_wheel(ctx, prog)                                   # aliased

    multisampled = ctx.framebuffer([ctx.renderbuffer((PANEL, PANEL), samples=4)])
    multisampled.use()
    multisampled.clear(*background)
    _draw_wheel(ctx, prog)
    resolved = ctx.texture((PANEL, PANEL), 4)
    ctx.copy_framebuffer(ctx.framebuffer([resolved]), multisampled)
    _composite(ctx, out, resolved, copied, 1)

    samples = ctx.texture((PANEL, PANEL), 4, samples=4)
    ctx.copy_framebuffer(ctx.framebuffer([samples]), multisampled)      # 4x into 4x: every sample
    _composite(ctx, out, samples, gaussian_resolve, 2, "samples")

    supersampled = ctx.texture((2 * PANEL, 2 * PANEL), 4)
    large = ctx.framebuffer([supersampled])
    large.use()
    large.clear(*background)
    _draw_wheel(ctx, prog)
    supersampled.filter = (moderngl.NEAREST, moderngl.NEAREST)
    _composite(ctx, out, supersampled, gaussian, 3)
    return out

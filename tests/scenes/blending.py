"""Blending into RGBA8, as llvmpipe blends (notes/llvmpipe-blending.md): the fragment colour to bytes first,
then 8-bit integer factors and mul_norm products, saturating sums and differences, MIN and MAX without
factors. Each band of rows is one state: every pair of moderngl's ten factors (and GL's SRC_ALPHA_SATURATE
and the constant factors, whose blend colour moderngl leaves at 0) with FUNC_ADD, the other four equations on
a few pairs, separate RGB and alpha factors and equations, moderngl's DEFAULT_BLENDING, ADDITIVE_BLENDING and
PREMULTIPLIED_ALPHA, and blending under a colour mask. In each band a first draw (BLEND off) writes random
stored bytes, a second blends source colours over them: exact k/255 values, halfway points, 0, 1, negative,
above 1, NaN and infinities. One Python source: OpenGL draws its translation."""

import moderngl
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import FULL_SCREEN, framebuffer

WIDTH, BAND = 32, 2
FACTORS = (moderngl.ZERO, moderngl.ONE, moderngl.SRC_COLOR, moderngl.ONE_MINUS_SRC_COLOR, moderngl.SRC_ALPHA,
           moderngl.ONE_MINUS_SRC_ALPHA, moderngl.DST_ALPHA, moderngl.ONE_MINUS_DST_ALPHA, moderngl.DST_COLOR,
           moderngl.ONE_MINUS_DST_COLOR)
GL_ONLY_FACTORS = (0x0308, 0x8001, 0x8002, 0x8003, 0x8004)   # SRC_ALPHA_SATURATE, CONSTANT_*: raw GL enums
EQUATIONS = (moderngl.FUNC_ADD, moderngl.FUNC_SUBTRACT, moderngl.FUNC_REVERSE_SUBTRACT, moderngl.MIN, moderngl.MAX)
PAIRS = [(a, b) for a in FACTORS for b in FACTORS] + [(f, g) for f in GL_ONLY_FACTORS
                                                        for g in (moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)]
# (blend_func, blend_equation, colour mask)
STATES = ([(pair, moderngl.FUNC_ADD, None) for pair in PAIRS] +
          [(pair, equation, None) for equation in EQUATIONS[1:]
           for pair in ((moderngl.ONE, moderngl.ONE), (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA),
                        (moderngl.DST_COLOR, moderngl.SRC_COLOR), (moderngl.ZERO, moderngl.ONE_MINUS_DST_ALPHA))] +
          [((moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ONE, moderngl.ZERO),
            (moderngl.FUNC_ADD, moderngl.MAX), None),
           ((moderngl.DST_ALPHA, moderngl.ONE, moderngl.ONE_MINUS_DST_ALPHA, moderngl.SRC_COLOR),
            (moderngl.FUNC_REVERSE_SUBTRACT, moderngl.FUNC_SUBTRACT), None),
           (moderngl.DEFAULT_BLENDING, moderngl.FUNC_ADD, None), (moderngl.ADDITIVE_BLENDING, moderngl.FUNC_ADD, None),
           (moderngl.PREMULTIPLIED_ALPHA, moderngl.FUNC_ADD, None),
           (moderngl.DEFAULT_BLENDING, moderngl.FUNC_ADD, (True, False, True, False)),
           ((moderngl.DST_ALPHA, moderngl.ONE), moderngl.FUNC_ADD, (False, True, True, False))])
SIZE = (WIDTH, BAND * len(STATES))
SPECIAL = np.array([0.0, -0.0, 1.0, 2.0, -1.0, np.nan, np.inf, -np.inf, 1e30, 1e-40, 0.5, 2.0 ** 31 / 255],
                   np.float32)

def vertex(in_pos: vec2) -> {}:
    return vec4(in_pos, 0.0, 1.0)

def fragment(gl_FragCoord: vec4, *, stored: sampler2D, source: sampler2D, layer: int) -> vec4:
    pixel = ivec2(gl_FragCoord.xy)
    return texelFetch(stored, pixel, 0) if layer == 0 else texelFetch(source, pixel, 0)

def source_colours(rng, count):
    k = rng.integers(0, 256, count)
    values = np.select([rng.random(count) < 0.3, rng.random(count) < 0.5],
                       [k / 255.0, (k + 0.5) / 255.0], rng.uniform(-0.2, 1.2, count)).astype(np.float32)
    nudged = rng.random(count) < 0.2
    values[nudged] = np.nextafter(values[nudged], rng.choice([-np.inf, np.inf], int(nudged.sum())))
    special = rng.random(count) < 0.08
    values[special] = rng.choice(SPECIAL, int(special.sum()))
    return values

def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(41)
    stored = ctx.texture(SIZE, 4, rng.integers(0, 256, SIZE[0] * SIZE[1] * 4, dtype=np.uint8).tobytes())
    source = ctx.texture(SIZE, 4, source_colours(rng, SIZE[0] * SIZE[1] * 4).tobytes(), dtype="f4")
    for texture in (stored, source):
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    stored.use(0)
    source.use(1)
    prog = program_pair(ctx, python=(vertex, fragment))
    prog["stored"].value, prog["source"].value = 0, 1
    quad = ctx.vertex_array(prog, [(ctx.buffer(FULL_SCREEN.tobytes()), "2f", "in_pos")])
    for band, (func, equation, mask) in enumerate(STATES):
        ctx.viewport = (0, band * BAND, SIZE[0], BAND)
        ctx.disable(moderngl.BLEND)
        fbo.color_mask = (True, True, True, True)
        fbo.use()
        prog["layer"].value = 0
        quad.render()
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = func
        ctx.blend_equation = equation
        if mask is not None:
            fbo.color_mask = mask
            fbo.use()
        prog["layer"].value = 1
        quad.render()
    ctx.disable(moderngl.BLEND)
    fbo.color_mask = (True, True, True, True)
    fbo.use()
    return fbo

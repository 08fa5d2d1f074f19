"""Texture lookups in a vertex shader: texture() (level of detail 0 there), textureLod, textureProj,
texelFetch and textureSize, on 'f1' and 'f4' textures with mipmaps, NEAREST and LINEAR, one point of a grid
per vertex; each vertex writes the 32 bits of one channel of its lookup into a flat varying, which covers
a 2x2-pixel square. One Python source: OpenGL draws its translation."""
import numpy as np

from pipeline.glsl import *
from pipeline.tools.scene import program_pair

from _scene_helpers import framebuffer

SIZE = (64, 48)
NEAREST, LINEAR, LINEAR_MIPMAP_LINEAR = 0x2600, 0x2601, 0x2703


def pack(bits: uint) -> vec4:
    return vec4(float((bits >> 24) & 255), float((bits >> 16) & 255), float((bits >> 8) & 255),
                float(bits & 255)) / 255.0


def vertex(in_pos: vec2, in_uv: vec4, in_channel: int, *, tex: sampler2D, which: int) -> {"v_colour": flat(vec4)}:
    if which == 0:
        c = texture(tex, in_uv.xy)
    elif which == 1:
        c = textureLod(tex, in_uv.xy, in_uv.z)
    elif which == 2:
        c = textureProj(tex, in_uv.xyw)
    else:
        c = texelFetch(tex, ivec2(in_uv.xy * 9.0), int(in_uv.z)) + vec4(textureSize(tex, 1).xyxy) * 0.0
    return vec4(in_pos, 0.0, 1.0), pack(floatBitsToUint(c[in_channel]))


def fragment(v_colour: vec4) -> vec4:
    return v_colour


def render(ctx):
    fbo = framebuffer(ctx, SIZE)
    rng = np.random.default_rng(17)
    prog = program_pair(ctx, python=(vertex, fragment))
    # one 2x2-pixel square per lookup: pixel centres (2i + 0.5, 2j + 0.5) .. (2i + 1.5, ...)
    columns, rows = SIZE[0] // 2, SIZE[1] // 2
    j, i = np.mgrid[0:rows, 0:columns]
    corners = np.array([(0, 0), (2, 0), (2, 2), (0, 0), (2, 2), (0, 2)], "f4")
    x = (2 * i[..., None] + corners[:, 0]) / SIZE[0] * 2 - 1
    y = (2 * j[..., None] + corners[:, 1]) / SIZE[1] * 2 - 1
    count = rows * columns
    uv = np.stack([rng.uniform(-1.5, 2.5, count), rng.uniform(-1.5, 2.5, count), rng.uniform(-1, 6, count),
                   rng.uniform(0.5, 2.0, count)], axis=1).astype("f4")
    uv[::7, 0] = np.array([np.nan, np.inf, -np.inf, 1e30, 0.5], "f4")[np.arange(len(uv[::7])) % 5]
    channel = np.arange(count) % 4
    rows_ = np.concatenate([np.stack([x.reshape(-1, 6), y.reshape(-1, 6)], axis=-1).reshape(-1, 2),
                            np.repeat(uv, 6, axis=0)], axis=1).astype("f4")
    vbo = ctx.buffer(rows_.tobytes())
    cbo = ctx.buffer(np.repeat(channel, 6).astype("i4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f 4f", "in_pos", "in_uv"), (cbo, "i", "in_channel")])
    prog["tex"].value = 0
    for k, (dtype, filter_) in enumerate((("f1", (LINEAR_MIPMAP_LINEAR, LINEAR)), ("f4", (LINEAR, LINEAR)),
                                          ("f1", (NEAREST, NEAREST)), ("f4", (LINEAR_MIPMAP_LINEAR, LINEAR)))):
        data = rng.integers(0, 256, 9 * 9 * 4).astype("u1") if dtype == "f1" else rng.uniform(-2, 2, 9 * 9 * 4).astype("f4")
        texture = ctx.texture((9, 9), 4, data.tobytes(), dtype=dtype)
        texture.build_mipmaps()
        texture.filter = filter_
        texture.use(0)
        for which in range(4):                          # each (texture, lookup) draws its 16th of the squares
            prog["which"].value = which
            per_group = count // 16
            vao.render(first=6 * per_group * (k * 4 + which), vertices=6 * per_group)
    return fbo

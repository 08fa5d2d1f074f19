"""The library's `textured` shader magnifying one small texture six times, as the course's chapter on
texture extension shows: columns REPEAT, CLAMP_TO_EDGE (the edge texel extends) and a border colour
(a sampler's CLAMP_TO_BORDER, the static colour), coordinates from -0.5 to 1.5; rows LINEAR (bilinear:
texels blend) and NEAREST (blocks). 192x128."""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program

from _scene_helpers import framebuffer

SIZE = (192, 128)


def render(ctx):
    fbo = framebuffer(ctx, SIZE, clear=(0.1, 0.1, 0.1, 1.0))
    prog = library_program(ctx, "textured")
    prog["tint"].value = (1.0, 1.0, 1.0, 1.0)
    prog["uv_transform"].value = (2.0, 2.0, -0.5, -0.5)
    prog["mvp"].write(np.identity(4, "f4").tobytes())
    square = np.array([(-0.9, -0.9, 0, 0, 0), (0.9, -0.9, 0, 1, 0), (0.9, 0.9, 0, 1, 1),
                       (-0.9, -0.9, 0, 0, 0), (0.9, 0.9, 0, 1, 1), (-0.9, 0.9, 0, 0, 1)], "f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(square.tobytes()), "3f 2f", "in_pos", "in_uv")])
    rng = np.random.default_rng(4)
    texels = rng.integers(0, 256, (5, 4, 4), dtype=np.uint8)      # 4x5 texels, odd sizes on purpose
    texels[..., 3] = 255
    texture = ctx.texture((4, 5), 4, texels.tobytes())
    texture.use(0)
    prog["tex"].value = 0
    border = ctx.sampler(border_color=(1.0, 0.8, 0.1, 1.0))
    for row, filter_ in enumerate((moderngl.LINEAR, moderngl.NEAREST)):
        for column in range(3):
            texture.filter = (filter_, filter_)
            texture.repeat_x = texture.repeat_y = column == 0
            if column == 2:
                border.filter = (filter_, filter_)
                border.use(0)
            ctx.viewport = (column * 64, (1 - row) * 64, 64, 64)
            vao.render()
            border.clear(0)
    return fbo

"""The library's `textured` shader on a checkerboard floor receding to the horizon, as the course's
texture-mapping chapter shows it: perspective-correct texture coordinates, and minification with and
without mipmaps. Left, the 256x256 texture with NEAREST and no mipmaps aliases into moiré towards the
horizon; right, after build_mipmaps, LINEAR_MIPMAP_LINEAR picks and blends levels from the 2x2 quad's
derivatives. 160x96, depth test."""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective

from _scene_helpers import framebuffer

SIZE = (160, 96)
EYE = np.array([0.0, 1.6, 2.0])


def checkerboard(size, squares):
    """RGBA8 texels: alternating squares, tinted by position so every level differs."""
    y, x = np.mgrid[0:size, 0:size]
    dark = ((x * squares // size) + (y * squares // size)) % 2 == 0
    texels = np.empty((size, size, 4), np.uint8)
    texels[..., 0] = np.where(dark, 40, 230)
    texels[..., 1] = np.where(dark, 60 + x * 120 // size, 220)
    texels[..., 2] = np.where(dark, 90 + y * 120 // size, 200)
    texels[..., 3] = 255
    return texels


def render(ctx):
    fbo = framebuffer(ctx, SIZE, depth_buffer=True, enable=moderngl.DEPTH_TEST)
    prog = library_program(ctx, "textured")
    prog["tint"].value = (1.0, 1.0, 1.0, 1.0)
    prog["uv_transform"].value = (8.0, 8.0, 0.0, 0.0)
    prog["mvp"].write(column_major(perspective(60.0, SIZE[0] / SIZE[1], 0.1, 100.0) @ look_at(EYE, (0, 0, -5))))
    floor = np.array([(-20, 0, 2, 0, 0), (20, 0, 2, 1, 0), (20, 0, -60, 1, 1),
                      (-20, 0, 2, 0, 0), (20, 0, -60, 1, 1), (-20, 0, -60, 0, 1)], "f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(floor.tobytes()), "3f 2f", "in_pos", "in_uv")])
    texels = checkerboard(256, 32).tobytes()
    nearest = ctx.texture((256, 256), 4, texels)
    nearest.filter = (moderngl.NEAREST, moderngl.NEAREST)
    mipmapped = ctx.texture((256, 256), 4, texels)
    mipmapped.build_mipmaps()
    prog["tex"].value = 0
    for texture, left in ((nearest, 0), (mipmapped, SIZE[0] // 2)):
        texture.use(0)
        ctx.viewport = (left, 0, SIZE[0] // 2, SIZE[1])
        vao.render()
    return fbo

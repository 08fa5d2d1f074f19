"""Addressing texels in a TextureView: a level's size and where texel (x, y, z) of it lies in the texels, as
texelFetch and textureSize read them and the filters build on. A level holds `depth` images of width x height
one after another: a cube's faces, an array's layers or a 3D texture's slices (1 in 2D)."""
from numba.extending import register_jitable

from . import texture_state as ts


@register_jitable
def level_fields(ints, level):
    """(offset, width, height) of a level held in the view."""
    row = ts.LEVEL_TABLE + ts.LEVEL_FIELDS * level
    return ints[row], ints[row + 1], ints[row + 2]


@register_jitable
def level_depth(ints, level):
    """The images of a level: faces, layers or slices."""
    return ints[ts.LEVEL_TABLE + ts.LEVEL_FIELDS * level + 3]


@register_jitable
def image_offset(ints, level, z):
    """(offset, width, height) of image z (face, layer or slice) of a level."""
    offset, width, height = level_fields(ints, level)
    return offset + z * width * height * 4, width, height


@register_jitable
def level_size(ints, lod):
    """textureSize: (width, height, depth) of level base + lod; zeros outside the levels a lookup may use
    (lp_build_size_query_soa). An array's depth is its layers, which no level minifies."""
    level = ints[ts.BASE_LEVEL] + lod
    if lod < 0 or level > ints[ts.LAST_LEVEL]:
        return 0, 0, 0
    _, width, height = level_fields(ints, level)
    return width, height, level_depth(ints, level)


@register_jitable
def texel_index(ints, x, y, z, lod):
    """Index of channel 0 of texel (x, y) of image z of level base + lod, or -1 outside the level (texelFetch
    then reads zeros, as llvmpipe's bounds check does; an array's layer is checked, not clamped)."""
    level = ints[ts.BASE_LEVEL] + lod
    if lod < 0 or level > ints[ts.LAST_LEVEL]:
        return -1
    offset, width, height = level_fields(ints, level)
    if x < 0 or y < 0 or z < 0 or x >= width or y >= height or z >= level_depth(ints, level):
        return -1
    return offset + ((z * height + y) * width + x) * 4

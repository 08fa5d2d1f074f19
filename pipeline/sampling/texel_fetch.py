"""Addressing texels in a TextureView: a level's size and where texel (x, y) of it lies in the texels, as
texelFetch and textureSize read them and the filters build on."""
from numba.extending import register_jitable

from . import texture_state as ts


@register_jitable
def level_fields(ints, level):
    """(offset, width, height) of a level held in the view."""
    row = ts.LEVEL_TABLE + ts.LEVEL_FIELDS * level
    return ints[row], ints[row + 1], ints[row + 2]


@register_jitable
def level_size(ints, lod):
    """textureSize: the size of level base + lod; (0, 0) outside the levels a lookup may use (lp_build_size_query_soa)."""
    level = ints[ts.BASE_LEVEL] + lod
    if lod < 0 or level > ints[ts.LAST_LEVEL]:
        return 0, 0
    _, width, height = level_fields(ints, level)
    return width, height


@register_jitable
def texel_index(ints, x, y, lod):
    """Index of channel 0 of texel (x, y) of level base + lod, or -1 outside the level (texelFetch then
    reads zeros, as llvmpipe's bounds check does)."""
    level = ints[ts.BASE_LEVEL] + lod
    if lod < 0 or level > ints[ts.LAST_LEVEL]:
        return -1
    offset, width, height = level_fields(ints, level)
    if x < 0 or y < 0 or x >= width or y >= height:
        return -1
    return offset + (y * width + x) * 4

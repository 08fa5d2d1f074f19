"""Attribute interpolation with llvmpipe's plane equations (lp_state_setup.c, lp_bld_interp.c).

Setup works on the unsnapped float32 window positions of the (re-ordered) triangle, every operation a
separate float32 step; a plane is (a0, dadx, dady) with a0 the value at the centre of pixel (0, 0), or with
multisampling at its corner (lp_state_setup.c:567: pixel_center 0). Per pixel the value is
fma(dady, y, fma(dadx, x, a0)) at the pixel's index, or with multisampling at index + 0.5 (lp_bld_interp.c
attribs_update_simple). Perspective-correct attributes are pre-multiplied by 1/w at the
vertices and multiplied by the reciprocal of the interpolated 1/w per pixel.
"""
import numpy as np

from ..shading.llvmpipe_math import fused_multiply_add as fma
from ..kernels.jit import kernel

PIXEL_CENTRE = np.float32(0.5)  # where a 1x plane's a0 is: pixel (0, 0)'s centre
_ONE = np.float32(1.0)


@kernel
def setup_deltas(x0, y0, x1, y1, x2, y2):
    """The triangle's edge deltas, scaled by 1/area: (dx01, dy01, dx20, dy20) * ooa."""
    dx01 = x0 - x1
    dy01 = y0 - y1
    dx20 = x2 - x0
    dy20 = y2 - y0
    ooa = _ONE / (dx01 * dy20 - dy01 * dx20)
    return dx01 * ooa, dy01 * ooa, dx20 * ooa, dy20 * ooa


@kernel
def depth_offset(x0, y0, z0, x1, y1, z1, x2, y2, z2, units, factor):
    """glPolygonOffset's offset of a filled triangle, one float32 for it from its setup-order vertices
    (lp_state_setup.c lp_do_offset_tri, notes/llvmpipe-depth-state.md section 2): the depth slope from its own
    cross product, max(|dz/dx|, |dz/dy|) (an unordered compare), times factor, plus `units` already scaled
    (depth_offset_units). Each step a float32 operation, no fma."""
    dx01, dy01, dz01 = x0 - x1, y0 - y1, z0 - z1
    dx20, dy20, dz20 = x2 - x0, y2 - y0, z2 - z0
    ooa = _ONE / (dx01 * dy20 - dy01 * dx20)
    res1 = dz20 * dy01 - dy20 * dz01
    res2 = dx20 * dz01 - dz20 * dx01
    dzdx, dzdy = abs(res1 * ooa), abs(res2 * ooa)
    slope = dzdx if not dzdx <= dzdy else dzdy
    return units + slope * factor


def depth_offset_units(units):
    """A polygon-offset unit on a Z24 buffer: float32(units * (1 / 0xffffff) * 2) in double; the 2 is
    llvmpipe's (lp_state_setup.c:794)."""
    return np.float32(float(np.float32(units)) * (1.0 / 0xFFFFFF) * 2)


@kernel
def plane(a0, a1, a2, x0, y0, dx01, dy01, dx20, dy20, centre):
    """(a0', dadx, dady) of the attribute with vertex values a0, a1, a2; deltas from setup_deltas; a0' at
    (centre, centre) of pixel (0, 0)."""
    da01 = a0 - a1
    da20 = a2 - a0
    dadx = da01 * dy20 - da20 * dy01
    dady = da20 * dx01 - da01 * dx20
    return a0 - (dadx * (x0 - centre) + dady * (y0 - centre)), dadx, dady


@kernel
def evaluate(a0, dadx, dady, px, py):
    """The plane at pixel (px, py), with px, py float32 pixel indices."""
    return fma(dady, py, fma(dadx, px, a0))

"""Attribute interpolation with llvmpipe's plane equations (lp_state_setup.c, lp_bld_interp.c).

Setup works on the unsnapped float32 window positions of the (re-ordered) triangle, every operation a
separate float32 step; a plane is (a0, dadx, dady) with a0 the value at the centre of pixel (0, 0). Per pixel
the value is fma(dady, y, fma(dadx, x, a0)). Perspective-correct attributes are pre-multiplied by 1/w at the
vertices and multiplied by the reciprocal of the interpolated 1/w per pixel.
"""
import numpy as np

from ..shading.llvmpipe_math import fused_multiply_add as fma
from ..kernels.jit import kernel

_HALF = np.float32(0.5)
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
def plane(a0, a1, a2, x0, y0, dx01, dy01, dx20, dy20):
    """(a0', dadx, dady) of the attribute with vertex values a0, a1, a2; deltas from setup_deltas."""
    da01 = a0 - a1
    da20 = a2 - a0
    dadx = da01 * dy20 - da20 * dy01
    dady = da20 * dx01 - da01 * dx20
    return a0 - (dadx * (x0 - _HALF) + dady * (y0 - _HALF)), dadx, dady


@kernel
def evaluate(a0, dadx, dady, px, py):
    """The plane at pixel (px, py), with px, py float32 pixel indices."""
    return fma(dady, py, fma(dadx, px, a0))

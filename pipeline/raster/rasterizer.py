"""Triangle setup and coverage: window coordinates snapped to 8 sub-pixel bits, integer edge functions with
llvmpipe's tie-break bias, evaluated at pixel centres (lp_setup_tri.c, lp_rast_tri_tmp.h).

Pixel (px, py) is covered iff all three edge functions are > 0 at its centre. With the bias of
`tie_break_bias`, left edges and the bottom edge (GL's y up) are inclusive: the GL fill rule for an FBO.
"""
import numpy as np

from ..kernels.jit import kernel

SUBPIXEL_BITS = 8
FIXED_ONE = 1 << SUBPIXEL_BITS
_HALF = np.float32(0.5)
_FIXED_ONE_F = np.float32(FIXED_ONE)


@kernel
def snap(window_coordinate):
    """round_half_even(float32((x - 0.5) * 256)): pixel centres land on multiples of 256."""
    return np.int64(np.rint((window_coordinate - _HALF) * _FIXED_ONE_F))


@kernel
def signed_area(x0, y0, x1, y1, x2, y2):
    """Twice the signed area in fixed point (int64): negative for a counter-clockwise triangle."""
    return (x0 - x1) * (y2 - y0) - (x2 - x0) * (y0 - y1)


@kernel
def edge_setup(xi, yi, xj, yj):
    """Edge from vertex i to vertex j of a clockwise (positive-area) triangle: (c, dcdx, dcdy), with the
    value at pixel (px, py) = c - dcdx*256*px + dcdy*256*py and llvmpipe's tie-break bias folded into c."""
    dcdx = yi - yj
    dcdy = xi - xj
    c = dcdx * xi - dcdy * yi
    if dcdx < 0 or (dcdx == 0 and dcdy > 0):
        c += 1
    return c, dcdx, dcdy


@kernel
def pixel_bounds(x0, x1, x2, limit):
    """Pixels whose centres (multiples of 256 in the snapped frame) can lie within [min, max], clamped to
    [0, limit): conservative, since coverage itself is decided by the edge functions."""
    low = min(x0, min(x1, x2))
    high = max(x0, max(x1, x2))
    first = max((low + FIXED_ONE - 1) >> SUBPIXEL_BITS, 0)
    last = min(high >> SUBPIXEL_BITS, limit - 1)
    return first, last


@kernel
def scissored(first, last, start, end):
    """Pixels first..last along one axis within the scissor's start..end - 1."""
    return max(first, start), min(last, end - 1)


@kernel
def edge_span(c, dcdx, dcdy, py, first, last):
    """The pixels first..last of row py where one edge function is > 0, as an interval: with
    A = c + dcdy*256*py and S = dcdx*256, E(px) = A - S*px > 0 solved exactly in integers."""
    a = c + dcdy * FIXED_ONE * py
    s = dcdx * FIXED_ONE
    if s > 0:
        last = min(last, (a - 1) // s)
    elif s < 0:
        first = max(first, (-a) // (-s) + 1)
    elif a <= 0:
        return 1, 0
    return first, last


@kernel
def covered_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last):
    """The covered pixels of row py, first..last: where all three edge functions are > 0."""
    first, last = edge_span(c0, dcdx0, dcdy0, py, first, last)
    first, last = edge_span(c1, dcdx1, dcdy1, py, first, last)
    return edge_span(c2, dcdx2, dcdy2, py, first, last)


NARROW = 8  # boxes narrower than this find their spans by testing pixels


@kernel
def covered_span_narrow(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last):
    """covered_span by testing each pixel of first..last (a triangle's covered pixels in a row are
    contiguous, since it is convex)."""
    e0 = c0 + dcdy0 * FIXED_ONE * py - dcdx0 * FIXED_ONE * first
    e1 = c1 + dcdy1 * FIXED_ONE * py - dcdx1 * FIXED_ONE * first
    e2 = c2 + dcdy2 * FIXED_ONE * py - dcdx2 * FIXED_ONE * first
    low, high = 1, 0
    for px in range(first, last + 1):
        if e0 > 0 and e1 > 0 and e2 > 0:
            if low > high:
                low = px
            high = px
        e0 -= dcdx0 * FIXED_ONE
        e1 -= dcdx1 * FIXED_ONE
        e2 -= dcdx2 * FIXED_ONE
    return low, high


@kernel
def row_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last):
    """The covered pixels of row py within first..last, by whichever of the two ways is quicker there."""
    if last - first < NARROW:  # a few pixels: testing them beats dividing
        return covered_span_narrow(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last)
    return covered_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last)


@kernel
def quad_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, c3, dcdx3, dcdy3, py, first, last):
    """The covered pixels of row py within first..last of a convex quadrilateral (a line's: raster/lines.py):
    where all four edge functions are > 0; a narrow one's by testing its pixels, as row_span does."""
    if last - first < NARROW:
        e0 = c0 + dcdy0 * FIXED_ONE * py - dcdx0 * FIXED_ONE * first
        e1 = c1 + dcdy1 * FIXED_ONE * py - dcdx1 * FIXED_ONE * first
        e2 = c2 + dcdy2 * FIXED_ONE * py - dcdx2 * FIXED_ONE * first
        e3 = c3 + dcdy3 * FIXED_ONE * py - dcdx3 * FIXED_ONE * first
        low, high = 1, 0
        for px in range(first, last + 1):
            if e0 > 0 and e1 > 0 and e2 > 0 and e3 > 0:
                if low > high:
                    low = px
                high = px
            e0 -= dcdx0 * FIXED_ONE
            e1 -= dcdx1 * FIXED_ONE
            e2 -= dcdx2 * FIXED_ONE
            e3 -= dcdx3 * FIXED_ONE
        return low, high
    first, last = covered_span(c0, dcdx0, dcdy0, c1, dcdx1, dcdy1, c2, dcdx2, dcdy2, py, first, last)
    return edge_span(c3, dcdx3, dcdy3, py, first, last)


BAND_BITS = 4  # rows are dealt to threads in bands of 16


@kernel
def owns_rows(part, n_parts, first_row, last_row):
    """Does thread `part` of `n_parts` own a band of rows first_row..last_row? (bands are dealt in turn)"""
    if first_row > last_row:
        return False
    first_band, last_band = first_row >> BAND_BITS, last_row >> BAND_BITS
    if last_band - first_band + 1 >= n_parts:
        return True
    for band in range(first_band, last_band + 1):
        if band % n_parts == part:
            return True
    return False

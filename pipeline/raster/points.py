"""Point setup and coverage, as llvmpipe's lp_setup_point.c draws a point sprite (notes/llvmpipe-points.md,
267,622 pixels, no mismatch): a square of fw = max(256, iround(256 * size)) sub-pixel units (the size at most
255) whose lower-left corner is iround(256 * (x - 0.5)) - fw / 2, covering pixel px iff X0 <= 256 px < X0 + fw
(the top-left fill rule on its four edges), rows alike. iround is util_iround, half away from zero in float32,
not the half-to-even of triangle snapping. The fragment stage sees constant planes (the vertex's values)
except gl_PointCoord, whose planes run across the square: s from left to right, t from top to bottom
(GL_POINT_SPRITE_COORD_ORIGIN's UPPER_LEFT, in a framebuffer with y up)."""
import numpy as np

from ..kernels.jit import kernel

MAX_POINT_SIZE = np.float32(255.0)     # LP_MAX_POINT_WIDTH (lp_limits.h): GL_POINT_SIZE_RANGE is (1, 255)
WIDE_POINT_THRESHOLD = 10000.0         # above it (with PROGRAM_POINT_SIZE) the draw module's wide-point stage runs
_HALF = np.float32(0.5)
_FIXED_ONE = np.float32(256.0)


@kernel
def iround(f):
    """util_iround on x86-64: (int)(f + 0.5f) or (int)(f - 0.5f), truncating, in float32."""
    return np.int64(f + _HALF) if f >= 0 else np.int64(f - _HALF)


@kernel
def fixed_width(size):
    """The square's side in 1/256 pixels: sizes above 255 are 255; 0, negative, NaN and -inf give one pixel."""
    if size > MAX_POINT_SIZE:
        size = MAX_POINT_SIZE
    fixed = _FIXED_ONE * size
    return max(256, iround(fixed)) if fixed >= 0 else 256


@kernel
def point_square(x, y, width, box):
    """(px_first, px_last, py_first, py_last): the pixels of a point at window (x, y) with side `width`
    (fixed_width) within box (x0, y0, x1, y1; x1 and y1 excluded)."""
    x0 = iround(_FIXED_ONE * (x - _HALF)) - width // 2
    y0 = iround(_FIXED_ONE * (y - _HALF)) - width // 2
    # 256 px >= x0 and 256 px < x0 + width: px from ceil(x0 / 256) to ceil((x0 + width) / 256) - 1
    px_first, px_last = -(-x0 // 256), -(-(x0 + width) // 256) - 1
    py_first, py_last = -(-y0 // 256), -(-(y0 + width) // 256) - 1
    return (max(px_first, box[0]), min(px_last, box[2] - 1), max(py_first, box[1]), min(py_last, box[3] - 1))


@kernel
def point_coord_planes(x, y, width, w0):
    """gl_PointCoord's planes (a0, dadx, dady for s, then t), perspective (times w0, as the fragment stage
    divides by it), as lp_setup_point.c texcoord_coef computes them: k = 256 / fw, a0 = 0.5 - (k x0 + 0 y0)
    with the 0.5 a double, x0 = x - 0.5."""
    k = _FIXED_ONE / np.float32(width)
    x0, y0 = x - _HALF, y - _HALF
    zero = np.float32(0.0)
    s_a0 = np.float32(0.5 - np.float64(k * x0 + zero * y0))
    t_a0 = np.float32(0.5 - np.float64(zero * x0 + (-k) * y0))
    return s_a0 * w0, k * w0, zero * w0, t_a0 * w0, zero * w0, (-k) * w0

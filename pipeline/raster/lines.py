"""Line setup and coverage, as llvmpipe's lp_setup_line.c draws an aliased line (notes/llvmpipe-lines.md,
7.2M pixels, no mismatch): a quadrilateral round(width) pixels across the minor axis (x-major iff |dx| >= |dy|),
its ends moved by the diamond-exit tests, snapped with util_iround (half away from zero, not the half-to-even
of triangle snapping), covered by the triangle edge test and fill rule on its four edges. Attributes have
planes along the major axis only, computed in C float32 from the line's first vertex as submitted."""
import numpy as np

from ..kernels.jit import kernel
from .points import iround

_HALF = np.float32(0.5)
_ONE = np.float32(1.0)
_ZERO = np.float32(0.0)
_FIXED_ONE = np.float32(256.0)


def fixed_line_width(width):
    """The quad's width in 1/256 pixels: the width clamped to [1, 255] (Mesa's CLAMP: NaN gives 1), rounded
    half away from zero (l.290, 360)."""
    width = np.float32(width)
    width = (np.float32(255.0) if width > 255 else width) if width > 1 else _ONE
    return int(iround(width)) * 256


@kernel
def _sign(x):
    return x >= _ZERO


@kernel
def _fraction(x):
    return x - np.floor(x)


@kernel
def _snap(v, offset):
    """subpixel_snap((v + offset) - 0.5): float32, then util_iround of * 256."""
    return iround(((v + offset) - _HALF) * _FIXED_ONE)


@kernel
def line_setup(x1, y1, x2, y2, width):
    """(drawn, X0, X1, X2, X3, Y0, Y1, Y2, Y3, info_dx, info_dy, ooa): the quad of the line from (x1, y1) to
    (x2, y2) (window coordinates, in the order setup receives them) of fixed width `width` (fixed_line_width),
    and what its attribute planes need (line_plane); not drawn when the ends are equal (lp_setup_line.c
    try_setup_line, l.282-544)."""
    dx, dy = x1 - x2, y1 - y2
    area = dx * dx + dy * dy
    if area == _ZERO:
        return False, 0, 0, 0, 0, 0, 0, 0, 0, _ZERO, _ZERO, _ZERO
    ooa = _ONE / area
    x1diff, y1diff = (x1 - np.floor(x1)) - _HALF, (y1 - np.floor(y1)) - _HALF
    x2diff, y2diff = (x2 - np.floor(x2)) - _HALF, (y2 - np.floor(y2)) - _HALF
    half_width = width // 2
    x_off = y_off = x_off_end = y_off_end = _ZERO
    if abs(dx) >= abs(dy):                                     # x-major
        dydx = dy / dx
        if y2diff == -_HALF and dy < _ZERO:
            y2diff = _HALF
        if abs(x1diff) + abs(y1diff) < _HALF:                  # diamond exit at the start
            draw_start = True
        elif _sign(x1diff) == _sign(-dx):
            draw_start = False
        elif _sign(-y1diff) != _sign(dy):
            draw_start = True
        else:
            yi = _fraction(y1) + x1diff * dydx
            draw_start = _ZERO < yi < _ONE
        if abs(x2diff) + abs(y2diff) < _HALF:                  # and at the end
            draw_end = False
        elif _sign(x2diff) != _sign(-dx):
            draw_end = False
        elif _sign(-y2diff) == _sign(dy):
            draw_end = True
        else:
            yi = _fraction(y2) + x2diff * dydx
            draw_end = _ZERO < yi < _ONE
        will_draw_start = _sign(-x1diff) != _sign(dx)
        will_draw_end = _sign(x2diff) == _sign(-dx) or x2diff == _ZERO
        info_dx, info_dy = dx * (_ONE + dydx * dydx), _ZERO
        if dx < _ZERO:                                          # v1 becomes the right end
            x1, y1, x2, y2 = x2, y2, x1, y1
            if will_draw_start != draw_start:
                x_off_end = -x1diff - _HALF
                y_off_end = x_off_end * dydx
            if will_draw_end != draw_end:
                x_off = -x2diff - _HALF
                y_off = x_off * dydx
        else:
            if will_draw_start != draw_start:
                x_off = -x1diff + _HALF
                y_off = x_off * dydx
            if will_draw_end != draw_end:
                x_off_end = -x2diff + _HALF
                y_off_end = x_off_end * dydx
        sx1, sx2 = _snap(x1, x_off), _snap(x2, x_off_end)
        sy1, sy2 = _snap(y1, y_off), _snap(y2, y_off_end)
        return (True, sx1, sx2, sx2, sx1, sy1 - half_width, sy2 - half_width, sy2 + half_width, sy1 + half_width,
                info_dx, info_dy, ooa)
    dxdy = dx / dy                                             # y-major
    if x2diff == -_HALF and dx < _ZERO:
        x2diff = _HALF
    if abs(x1diff) + abs(y1diff) < _HALF:
        draw_start = True
    elif _sign(-y1diff) == _sign(dy):
        draw_start = False
    elif _sign(x1diff) != _sign(-dx):
        draw_start = True
    else:
        xi = _fraction(x1) + y1diff * dxdy
        draw_start = _ZERO < xi < _ONE
    if abs(x2diff) + abs(y2diff) < _HALF:
        draw_end = False
    elif _sign(-y2diff) != _sign(dy):
        draw_end = False
    elif _sign(x2diff) == _sign(-dx):
        draw_end = True
    else:
        xi = _fraction(x2) + y2diff * dxdy
        draw_end = _ZERO <= xi < _ONE                          # >= here alone (l.492)
    will_draw_start = _sign(y1diff) == _sign(dy)
    will_draw_end = _sign(-y2diff) == _sign(dy) or y2diff == _ZERO
    info_dx, info_dy = _ZERO, dy * (_ONE + dxdy * dxdy)
    if dy > _ZERO:                                              # v1 becomes the lower end
        x1, y1, x2, y2 = x2, y2, x1, y1
        if will_draw_start != draw_start:
            y_off_end = -y1diff + _HALF
            x_off_end = y_off_end * dxdy
        if will_draw_end != draw_end:
            y_off = -y2diff + _HALF
            x_off = y_off * dxdy
    else:
        if will_draw_start != draw_start:
            y_off = -y1diff - _HALF
            x_off = y_off * dxdy
        if will_draw_end != draw_end:
            y_off_end = -y2diff - _HALF
            x_off_end = y_off_end * dxdy
    sx1, sx2 = _snap(x1, x_off), _snap(x2, x_off_end)
    sy1, sy2 = _snap(y1, y_off), _snap(y2, y_off_end)
    return (True, sx1 - half_width, sx2 - half_width, sx2 + half_width, sx1 + half_width, sy1, sy2, sy2, sy1,
            info_dx, info_dy, ooa)


@kernel
def quad_bounds(v0, v1, v2, v3, low_limit, high_limit):
    """The pixels whose centres lie in [min, max) of the quad's corners on one axis, within the limits
    (l.546-571)."""
    low = min(min(v0, v1), min(v2, v3))
    high = max(max(v0, v1), max(v2, v3))
    return max((low + 255) >> 8, low_limit), min(((high + 255) >> 8) - 1, high_limit)


@kernel
def line_plane(a1, a2, x1, y1, info_dx, info_dy, ooa):
    """(a0, dadx, dady) of an attribute with values a1, a2 at the line's first and second vertex (as
    submitted; x1, y1 the first's window position): lp_setup_line.c linear_coef, C float32 without fma, a0 at
    the centre of pixel (0, 0)."""
    da21 = a1 - a2
    dadx = (da21 * info_dx) * ooa
    dady = (da21 * info_dy) * ooa
    return a1 - (dadx * (x1 - _HALF) + dady * (y1 - _HALF)), dadx, dady

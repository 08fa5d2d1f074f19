"""Cube maps as llvmpipe samples them (gallivm/lp_bld_sample.c lp_build_cube_lookup, lp_build_cube_new_coords;
lp_bld_sample_soa.c's seamless branch of lp_build_sample_image_linear; measured in
notes/llvmpipe-sampling-cube-array-3d-shadow.md section 1, 2.4M lookups, no mismatch): the face a direction
points at and the coordinates on it, the level of detail from the direction's derivatives taken through the
face's projection per pixel, and LINEAR filtering across the faces' edges. moderngl enables
GL_TEXTURE_CUBE_MAP_SEAMLESS, so every cube is seamless; the wraps are CLAMP_TO_EDGE (binding.py forces them).

Faces are GL's order: +X, -X, +Y, -Y, +Z, -Z (0 to 5). Compares are unordered (true for NaN) and maxps-like,
as the generated code's are; denormals are zero because the stage loops run with DAZ set."""
import numpy as np
from numba.extending import register_jitable

from ..shading.integer import floatBitsToInt, int_of_float
from ..shading.llvmpipe_math import _floor
from . import float_path
from . import texture_state as ts
from .float_path import _maxps, decode, lerp
from .lod import exponent, _INFINITE_EXPONENT, _scaled_square
from .texel_fetch import level_fields

_ZERO = np.float32(0.0)
_HALF = np.float32(0.5)
_ONE = np.float32(1.0)
_THIRD = np.float32(1.0 / 3.0)


@register_jitable
def face_of(s, t, r):
    """(face, sc, tc, ma): the face of direction (s, t, r) (|r| >= max(|s|, |t|): Z; else |s| > |t|: X; else Y;
    the sign bit of the major axis ma picks + or -) and the minor axes with ma's sign applied (lp_bld_sample.c
    1840-1870)."""
    abs_s, abs_t, abs_r = abs(s), abs(t), abs(r)
    s_greater = not abs_s <= abs_t
    z_major = not abs_r < _maxps(abs_s, abs_t)
    ma = r if z_major else s if s_greater else t
    negative = floatBitsToInt(ma) < 0
    face = (4 if z_major else 0 if s_greater else 2) + (1 if negative else 0)
    return face, minor_axes(face, negative, s, t, r), ma


@register_jitable
def minor_axes(face, negative, s, t, r):
    """(sc, tc) of a direction, or of its derivative, on a face (-x flips the sign bit, as the XOR there)."""
    if face < 2:
        return (r if negative else -r), -t
    if face < 4:
        return s, (-r if negative else r)
    return (-s if negative else s), -t


@register_jitable
def major_axis(face, s, t, r):
    return s if face < 2 else t if face < 4 else r


@register_jitable
def face_coordinates(sc, tc, ma, with_derivatives):
    """(s, t) on the face in [0, 1]. A lookup whose lod comes from derivatives computes 0.5 * (1 / ma), which
    gives NaN at ma = 0; the others 0.5 / |ma|, 0 at ma = 0 (lp_bld_sample.c 1764, 1893)."""
    if with_derivatives:
        scale = abs(_HALF * (_ONE / ma))
    else:
        magnitude = abs(ma)
        scale = _HALF / magnitude if not magnitude <= _ZERO else _ZERO
    return sc * scale + _HALF, tc * scale + _HALF


@register_jitable
def needs_derivatives(ints, explicit_lod):
    """lp_bld_sample_soa.c:2586: the lod comes from derivatives (a mip filter or different min and mag filters,
    a lod not fixed by min lod == max lod, and no explicit lod)."""
    return (ints[ts.MIP_FILTER] != ts.MIP_NONE or ints[ts.MIN_FILTER] != ints[ts.MAG_FILTER]) and \
        not ints[ts.MIN_MAX_LOD_EQUAL] and not explicit_lod


@register_jitable
def _face_derivative(face, negative, sc, tc, inverse, half_inverse, ds, dt, dr):
    """The derivative of the face coordinates along one screen axis (lp_bld_sample.c 1893-2016), op by op."""
    sd, td = minor_axes(face, negative, ds, dt, dr)
    q = major_axis(face, ds, dt, dr) * inverse
    return (sd - q * sc) * half_inverse, (td - q * tc) * half_inverse


@register_jitable
def rho2(ints, s, t, r, dx, dy):
    """rho^2 of one pixel from the derivatives of its direction (dx, dy: (ds, dt, dr) along x and y): each
    through the pixel's face projection, then
    max((N ds/dx)^2 + (N dt/dx)^2, ...) with N the base level's size; inf or NaN gives 0 (lp_build_rho)."""
    face, (sc, tc), ma = face_of(s, t, r)
    negative = floatBitsToInt(ma) < 0
    inverse = _ONE / ma
    half_inverse = _HALF * inverse
    dsx, dtx = _face_derivative(face, negative, sc, tc, inverse, half_inverse, dx[0], dx[1], dx[2])
    dsy, dty = _face_derivative(face, negative, sc, tc, inverse, half_inverse, dy[0], dy[1], dy[2])
    _, size, _ = level_fields(ints, ints[ts.BASE_LEVEL])
    n = np.float32(size)
    rho = _maxps(_scaled_square(dsx, n) + _scaled_square(dtx, n), _scaled_square(dsy, n) + _scaled_square(dty, n))
    return _ZERO if exponent(rho) == _INFINITE_EXPONENT else rho


@register_jitable
def _across_x(face, below, y, m):
    """The face and texel across the left (below) or right edge of a face (lp_build_cube_new_coords)."""
    if face == 0:
        return (4, m, y) if below else (5, 0, y)
    if face == 1:
        return (5, m, y) if below else (4, 0, y)
    if face == 2:
        return (1, y, 0) if below else (0, m - y, 0)
    if face == 3:
        return (1, m - y, m) if below else (0, y, m)
    if face == 4:
        return (1, m, y) if below else (0, 0, y)
    return (0, m, y) if below else (1, 0, y)


@register_jitable
def _across_y(face, below, x, m):
    """The face and texel across the bottom (below) or top edge of a face."""
    if face == 0:
        return (2, m, m - x) if below else (3, m, x)
    if face == 1:
        return (2, 0, x) if below else (3, 0, m - x)
    if face == 2:
        return (5, m - x, 0) if below else (4, x, 0)
    if face == 3:
        return (4, x, m) if below else (5, m - x, m)
    if face == 4:
        return (2, x, m) if below else (3, x, 0)
    return (2, m - x, 0) if below else (3, m - x, m)


@register_jitable
def _tap(face, x, x_off, x_below, y, y_clamped, y_off, y_below, m):
    """(face, x, y) of one tap: across the x edge if x fell off (with y clamped, even at a corner), else across
    the y edge if y fell off, else on the face."""
    if x_off:
        return _across_x(face, x_below, y_clamped, m)
    if y_off:
        return _across_y(face, y_below, x, m)
    return face, x, y


@register_jitable
def _fetch(view, offset, size, tap, channel):
    """A tap's texel. Only a NaN minor axis puts a tap beyond the face (t NaN picks face Z whatever |s| is):
    llvmpipe then reads outside the face's memory (notes section 1.2); the emulator reads the face's nearest
    texel."""
    face, x, y = tap
    x, y = min(max(x, 0), size - 1), min(max(y, 0), size - 1)
    return decode(view.ints, view.texels[offset + ((face * size + y) * size + x) * 4 + channel])


@register_jitable
def _seamless_channel(view, offset, size, taps, fs, ft, weights, corner, channel):
    t00, t01, t10, t11 = taps
    v00, v01 = _fetch(view, offset, size, t00, channel), _fetch(view, offset, size, t01, channel)
    v10, v11 = _fetch(view, offset, size, t10, channel), _fetch(view, offset, size, t11, channel)
    if not corner:
        return lerp(ft, lerp(fs, v00, v01), lerp(fs, v10, v11))
    w00, w01, w10, w11 = weights
    c = w00 * v00
    c = w01 * v01 + c
    c = w10 * v10 + c
    return w11 * v11 + c


@register_jitable
def seamless_taps(size, s, t):
    """The taps and weights of a seamless bilinear lookup at (s, t) on a face of a size x size level:
    ((x0, x1, fs), (y0, y1, ft)) and the falls-off flags (lp_bld_sample_soa.c:1141-1320)."""
    n = np.float32(size)
    u = _maxps(s, _ZERO) * n - _HALF
    v = _maxps(t, _ZERO) * n - _HALF
    floor_u, floor_v = _floor(u), _floor(v)
    x0, y0 = int_of_float(floor_u), int_of_float(floor_v)
    return x0, x0 + 1, u - floor_u, y0, y0 + 1, v - floor_v


@register_jitable
def filter_level(view, level, face, s, t, linear):
    """The four channels (float32) of one level of a cube at (s, t) on `face`: NEAREST on the face, or LINEAR
    across its edges. A tap off an edge is read from the neighbouring face; where a tap is off two edges (a
    cube corner) its weight is 0 and a third of it goes to each other tap, all in float32 without fma (the
    corner formula: llvmpipe applies it to a whole 8-pixel vector when any pixel of it has a corner; here per
    pixel)."""
    if not linear:
        return float_path.filter_level(view, level, face, s, t, False, 0, 0)
    offset, size, _ = level_fields(view.ints, level)
    m = size - 1
    x0, x1, fs, y0, y1, ft = seamless_taps(size, s, t)
    x0_off, x1_off, y0_off, y1_off = x0 < 0, x1 > m, y0 < 0, y1 > m
    y0c, y1c = max(y0, 0), min(y1, m)
    taps = (_tap(face, x0, x0_off, True, y0, y0c, y0_off, True, m),
            _tap(face, x1, x1_off, False, y0, y0c, y0_off, True, m),
            _tap(face, x0, x0_off, True, y1, y1c, y1_off, False, m),
            _tap(face, x1, x1_off, False, y1, y1c, y1_off, False, m))
    corner = (x0_off or x1_off) and (y0_off or y1_off)
    weights = corner_weights(fs, ft, x0_off, x1_off, y0_off, y1_off) if corner else (_ZERO, _ZERO, _ZERO, _ZERO)
    return (_seamless_channel(view, offset, size, taps, fs, ft, weights, corner, 0),
            _seamless_channel(view, offset, size, taps, fs, ft, weights, corner, 1),
            _seamless_channel(view, offset, size, taps, fs, ft, weights, corner, 2),
            _seamless_channel(view, offset, size, taps, fs, ft, weights, corner, 3))


@register_jitable
def corner_weights(fs, ft, x0_off, x1_off, y0_off, y1_off):
    """The bilinear weights of taps 00, 01, 10, 11 with the corner tap's spread over the other three."""
    wx0, wy0 = _ONE - fs, _ONE - ft
    w00, w01, w10, w11 = wx0 * wy0, fs * wy0, wx0 * ft, fs * ft
    c00, c01, c10, c11 = x0_off and y0_off, x1_off and y0_off, x0_off and y1_off, x1_off and y1_off
    spread = (w00 if c00 else w01 if c01 else w10 if c10 else w11 if c11 else _ZERO) * _THIRD
    return (_ZERO if c00 else w00 + spread, _ZERO if c01 else w01 + spread, _ZERO if c10 else w10 + spread,
            _ZERO if c11 else w11 + spread)

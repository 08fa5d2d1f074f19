"""sampling.lod: llvmpipe's rho, level of detail and mip level selection, on values worked out by hand from
the rules of notes/llvmpipe-derivatives-lod.md section 2 (and its NumPy model, notes/checks/
derivatives_lod.py), in plain Python and compiled."""
import numba
import numpy as np
import pytest

from pipeline.sampling import lod
from pipeline.sampling import texture_state as ts

from .views import mipmapped_view

f32 = np.float32
NEAREST, LINEAR = 0x2600, 0x2601
NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST = 0x2700, 0x2701
NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = 0x2702, 0x2703


def _levels(width, height):
    count = int(max(width, height)).bit_length()
    return [np.zeros((max(1, height >> k), max(1, width >> k), 4), np.uint8) for k in range(count)]


def _view(min_filter, mag_filter=LINEAR, size=(16, 8), **state):
    return mipmapped_view(_levels(*size), (min_filter, mag_filter), **state)


_compiled = {name: numba.njit(getattr(lod, name)) for name in
             ("fast_log2", "quad_rho2", "gradient_rho2", "implicit_levels", "biased_levels", "explicit_levels")}


@pytest.fixture(params=["python", "compiled"])
def call(request):
    """Calls a lod function as plain Python (as debug mode does: NaN and inf arithmetic are values, not
    warnings) or through Numba."""
    def python(name, *args):
        with np.errstate(all="ignore"):
            return getattr(lod, name)(*args)
    return python if request.param == "python" else lambda name, *args: _compiled[name](*args)


def _same(got, wanted):
    level0, level1, weight, minified = got
    return (int(level0), int(level1), f32(weight).view(np.int32), bool(minified)) == \
        (wanted[0], wanted[1], f32(wanted[2]).view(np.int32), wanted[3])


def test_fast_log2_is_exponent_plus_mantissa_in_one_float_add(call):
    for x, wanted in [(1.0, 0.0), (2.0, 1.0), (3.0, 1.5), (0.75, -0.5), (0.0, -127.0), (np.inf, 128.0),
                      (np.nan, 128.5),
                      (2.0 ** 30 * (1 + 2.0 ** -23), 30.0)]:    # the mantissa's low bits are rounded away
        assert f32(call("fast_log2", f32(x))).view(np.int32) == f32(wanted).view(np.int32), x


def test_quad_rho2_uses_the_top_left_right_and_bottom_lanes_and_the_base_level_size(call):
    view = _view(LINEAR_MIPMAP_LINEAR, size=(16, 8))
    # dsdx = 0.25 -> 4 texels, dtdx = 0 ; dsdy = 0, dtdy = 0.125 -> 1 texel: rho_x^2 = 16 wins
    assert call("quad_rho2", view.ints, f32(0.5), f32(0.5), f32(0.75), f32(0.5), f32(0.5), f32(0.625)) == 16.0
    based = _view(LINEAR_MIPMAP_LINEAR, size=(16, 8), base=1)    # 8x4 at the base level
    assert call("quad_rho2", based.ints, f32(0.5), f32(0.5), f32(0.75), f32(0.5), f32(0.5), f32(0.625)) == 4.0
    # a NaN rho_x gives rho_y (maxps), no inf/NaN check on this path
    assert call("quad_rho2", view.ints, f32(0.5), f32(0.5), f32(np.nan), f32(0.5), f32(0.5), f32(0.75)) == 4.0


def test_gradient_rho2_zeroes_infinite_and_nan_rho(call):
    view = _view(LINEAR_MIPMAP_LINEAR, size=(16, 8))
    assert call("gradient_rho2", view.ints, f32(0.25), f32(0.0), f32(0.0), f32(0.25)) == 16.0
    assert call("gradient_rho2", view.ints, f32(np.inf), f32(0.0), f32(0.0), f32(0.25)) == 0.0
    assert call("gradient_rho2", view.ints, f32(0.0), f32(0.0), f32(0.0), f32(np.nan)) == 0.0
    # maxps(NaN, rho_y) = rho_y, which is finite
    assert call("gradient_rho2", view.ints, f32(np.nan), f32(0.0), f32(0.0), f32(0.25)) == 4.0


def test_nearest_mipmaps_without_adjustments_take_the_exponent_shortcut(call):
    default, clamped = _view(NEAREST_MIPMAP_NEAREST), _view(NEAREST_MIPMAP_NEAREST, lods=(-1000, 10))
    # rho^2 = 2^5: the shortcut gives (5 + 1) >> 1 = 3, the general path rint(0.5 * 5) = 2 (ties to even)
    assert _same(call("implicit_levels", default.ints, default.floats, f32(32.0)), (3, 3, 0.0, True))
    assert _same(call("implicit_levels", clamped.ints, clamped.floats, f32(32.0)), (2, 2, 0.0, True))
    # rho^2 = 1 is magnification, the least above it minification
    assert _same(call("implicit_levels", default.ints, default.floats, f32(1.0)), (0, 0, 0.0, False))
    assert _same(call("implicit_levels", default.ints, default.floats, np.nextafter(f32(1), f32(2))),
                 (0, 0, 0.0, True))
    # beyond the last level (16x8: levels 0 to 4)
    assert _same(call("implicit_levels", default.ints, default.floats, f32(2.0 ** 20)), (4, 4, 0.0, True))


def test_linear_mipmaps_take_half_the_fast_log2(call):
    view = _view(LINEAR_MIPMAP_LINEAR)
    assert _same(call("implicit_levels", view.ints, view.floats, f32(8.0)), (1, 2, 0.5, True))   # 0.5 * 3
    assert _same(call("implicit_levels", view.ints, view.floats, f32(3.0)), (0, 1, 0.75, True))  # 0.5 * 1.5
    assert _same(call("implicit_levels", view.ints, view.floats, f32(0.25)), (0, 0, 0.0, False))
    assert _same(call("implicit_levels", view.ints, view.floats, f32(2.0 ** 9)), (4, 4, 0.0, True))
    assert _same(call("biased_levels", view.ints, view.floats, f32(8.0), f32(-2.0)), (0, 0, 0.0, False))
    assert _same(call("biased_levels", view.ints, view.floats, f32(8.0), f32(1.25)), (2, 3, 0.75, True))


def test_explicit_lods_round_half_to_even_and_overflow_to_the_base_level(call):
    nearest, linear = _view(NEAREST_MIPMAP_NEAREST), _view(NEAREST_MIPMAP_LINEAR, NEAREST)
    for value, wanted in [(2.5, (2, 2)), (3.5, (4, 4)), (-0.7, (0, 0)), (9.0, (4, 4)), (np.nan, (0, 0)),
                          (np.inf, (0, 0)), (1e10, (0, 0)), (2147483520.0, (4, 4)), (-np.inf, (0, 0))]:
        got = call("explicit_levels", nearest.ints, nearest.floats, f32(value))
        assert (int(got[0]), int(got[1])) == wanted, value
    for value, wanted in [(2.25, (2, 3, 0.25)), (3.999, (3, 4, f32(3.999) - f32(3.0))), (4.5, (4, 4, 0.0)),
                          (-0.5, (0, 0, 0.0)), (np.nan, (0, 0, 0.0)), (np.inf, (0, 0, 0.0))]:
        got = call("explicit_levels", linear.ints, linear.floats, f32(value))
        assert _same(got, wanted + (not value <= 0,)), value


def test_sampler_lods_clamp_after_the_bias_and_decide_minification(call):
    clamped = _view(LINEAR_MIPMAP_LINEAR, lods=(1.5, 1000))
    assert clamped.ints[ts.APPLY_MIN_LOD] and not clamped.ints[ts.APPLY_MAX_LOD]
    assert _same(call("explicit_levels", clamped.ints, clamped.floats, f32(-2.0)), (1, 2, 0.5, True))
    assert _same(call("implicit_levels", clamped.ints, clamped.floats, f32(0.0)), (1, 2, 0.5, True))
    capped = _view(LINEAR_MIPMAP_LINEAR, lods=(0, 3.25))
    assert _same(call("explicit_levels", capped.ints, capped.floats, f32(np.nan)), (3, 4, 0.25, True))
    assert _same(call("explicit_levels", capped.ints, capped.floats, f32(np.inf)), (3, 4, 0.25, True))
    biased = _view(LINEAR_MIPMAP_LINEAR, lods=(0, 3.25), lod_bias=1.5)
    assert _same(call("explicit_levels", biased.ints, biased.floats, f32(1.0)), (2, 3, 0.5, True))
    assert _same(call("explicit_levels", biased.ints, biased.floats, f32(2.0)), (3, 4, 0.25, True))
    for lods, wanted in [((2, 2), (2, 3, 0.0, True)), ((-2, 0), (0, 1, 0.0, False))]:   # min lod stored as 0
        equal = _view(LINEAR_MIPMAP_LINEAR, lods=lods)
        assert equal.ints[ts.MIN_MAX_LOD_EQUAL]
        for value in (-3.0, 0.7, np.nan):
            assert _same(call("explicit_levels", equal.ints, equal.floats, f32(value)), wanted)
            assert _same(call("implicit_levels", equal.ints, equal.floats, f32(value)), wanted)


def test_base_and_max_level_bound_the_levels(call):
    view = _view(LINEAR_MIPMAP_LINEAR, size=(64, 64), base=2, max_level=5)
    assert (view.ints[ts.BASE_LEVEL], view.ints[ts.LAST_LEVEL]) == (2, 5)
    assert _same(call("explicit_levels", view.ints, view.floats, f32(-1.0)), (2, 2, 0.0, False))
    assert _same(call("explicit_levels", view.ints, view.floats, f32(1.5)), (3, 4, 0.5, True))
    assert _same(call("explicit_levels", view.ints, view.floats, f32(2.75)), (4, 5, 0.75, True))
    assert _same(call("explicit_levels", view.ints, view.floats, f32(3.0)), (5, 5, 0.0, True))


def test_no_lod_is_computed_without_a_mip_filter_and_with_one_image_filter(call):
    view = _view(LINEAR, LINEAR, lods=(2, 2))
    assert not view.ints[ts.MIN_MAX_LOD_EQUAL]
    assert _same(call("explicit_levels", view.ints, view.floats, f32(5.0)), (0, 0, 0.0, True))
    differ = _view(NEAREST, LINEAR, lods=(2, 2))      # min != mag: the lod chooses the filter
    assert _same(call("explicit_levels", differ.ints, differ.floats, f32(-5.0)), (0, 0, 0.0, True))

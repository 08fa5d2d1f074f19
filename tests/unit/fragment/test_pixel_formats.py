"""Depth and colour conversions to the framebuffer's formats (z24, unorm8), against values worked out by hand."""
import numpy as np

from pipeline.fragment import pixel_formats

f32 = np.float32


WHOLE_RANGE = (f32(0.0), f32(1.0))


def test_z24_conversion():
    assert pixel_formats.to_z24(f32(0.0), *WHOLE_RANGE) == 0
    assert pixel_formats.to_z24(f32(1.0), *WHOLE_RANGE) == 0xFFFFFF
    assert pixel_formats.to_z24(f32(0.5), *WHOLE_RANGE) == 8388608      # 8388607.5 rounds to even
    assert pixel_formats.to_z24(f32(-3.0), *WHOLE_RANGE) == 0 and pixel_formats.to_z24(f32(7.0), *WHOLE_RANGE) == 0xFFFFFF
    assert pixel_formats.to_z24(f32("nan"), *WHOLE_RANGE) == 0xFFFFFF  # x86 minps(NaN, 1) is 1 (lp_build_clamp)
    assert pixel_formats.clear_z24(0.5) == 8388608
    # a scissored clear's quad: float32(0.1) * 2 - 1 = -0.8 (float32), * 0.5 + 0.5 = 0.09999999, * 0xffffff
    # = 1677721.4, where util_pack_z rounds 0.1 * 0xffffff = 1677721.5 up
    assert pixel_formats.quad_clear_z24(0.1) == 1677721 and pixel_formats.clear_z24(0.1) == 1677722
    # the depth clamp's ends bound z after [0, 1]: float32(0.9) * 0xffffff is 15099493 once rounded to float32
    assert pixel_formats.to_z24(f32(0.95), f32(0.25), f32(0.9)) == 15099493
    assert pixel_formats.to_z24(f32(-1.0), f32(0.25), f32(0.9)) == round(f32(0.25) * f32(0xFFFFFF))


def test_unorm8_rounding():
    cases = {0.5: 128, 1.0: 255, 0.0: 0, 2.0: 255, -1.0: 0, 127.5 / 255: 128, 0.1: 26, float("nan"): 0}
    for value, byte in cases.items():
        assert pixel_formats.to_unorm8(f32(value)) == byte, value

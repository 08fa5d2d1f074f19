"""TextureViews of mipmapped textures built by hand, as sampling.binding packs them, for the sampling
tests: the levels are given, not made by build_mipmaps."""
import numpy as np

import pipeline
from pipeline.sampling import texture_state as ts
from pipeline.sampling.binding import SamplerState, _pack


def quantised_lod_bias(bias):
    """util_quantize_lod_bias (src/util/u_math.h:806-810): clamped to [-16, 16], rounded to 1/256."""
    bias = min(max(bias, -16.0), 16.0)
    return float(np.float32(np.sign(bias) * np.floor(abs(bias) * 256 + 0.5) / 256))


def mipmapped_view(levels, filter, dtype="f1", lods=None, base=0, max_level=1000, lod_bias=0.0, repeat=True):
    """The view of a texture of `levels` ((height, width, 4) arrays, level 0 first) with (min, mag) filter,
    read through a sampler with (min_lod, max_lod) `lods` if given, GL_TEXTURE_BASE_LEVEL `base`,
    GL_TEXTURE_MAX_LEVEL `max_level` and GL_TEXTURE_LOD_BIAS `lod_bias`."""
    ctx = pipeline.create_context()
    height, width = levels[0].shape[:2]
    texture = ctx.texture((width, height), 4, dtype=dtype)
    texture._levels = [np.ascontiguousarray(level, texture._format.storage) for level in levels]
    texture._max_level = len(levels) - 1
    texture._base_level, texture._gl_max_level = base, max_level
    texture.filter = filter
    texture.repeat_x = texture.repeat_y = repeat
    sampler = None
    if lods is not None:
        sampler = ctx.sampler(filter=filter, min_lod=lods[0], max_lod=lods[1], repeat_x=repeat, repeat_y=repeat)
    view = _pack(texture, SamplerState(texture, sampler), False)
    view.floats[ts.LOD_BIAS] = quantised_lod_bias(lod_bias)
    return view


def level_count(width, height):
    return int(max(width, height)).bit_length()


def random_levels(rng, width, height, dtype):
    """Random texels for every level of a width x height texture: bytes for 'f1', floats in [-4, 4] for 'f4'
    (no -0, denormal or infinite texel: llvmpipe's lerp with a zero weight, fma(0, c1 - c0, c0), keeps c0
    only for ordinary values, and it lerps every pixel of a vector when one needs it)."""
    levels = []
    for k in range(level_count(width, height)):
        shape = (max(1, height >> k), max(1, width >> k), 4)
        if dtype == "f1":
            levels.append(rng.integers(0, 256, shape).astype(np.uint8))
        else:
            levels.append(rng.uniform(-4, 4, shape).astype(np.float32))
    return levels

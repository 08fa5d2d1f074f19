"""ctx.texture and ctx.sampler behave as moderngl's: the bytes written and read back for every dtype and
component count (rows padded to the alignment), partial writes, the state each starts with, and the errors
for bad input."""
import numpy as np
import pytest

import pipeline
from pipeline import Error
from pipeline.sampling.texel_formats import FORMATS
from tests.helpers import on_both

SIZE = (5, 3)


def _random_bytes(count, seed):
    return np.random.default_rng(seed).integers(0, 256, count, dtype=np.uint8).tobytes()


def _valid_bytes(dtype, count, seed):
    """Random texels of a dtype; a half float's random bits may be a NaN, which GL keeps as it is."""
    itemsize = np.dtype(FORMATS[dtype].storage).itemsize
    return _random_bytes(count * itemsize, seed)


@pytest.mark.gl
def test_texels_written_are_read_back_as_in_moderngl():
    def round_trips(ctx):
        found = []
        for seed, dtype in enumerate(FORMATS):
            for components in (1, 2, 3, 4):
                data = _valid_bytes(dtype, SIZE[0] * SIZE[1] * components, seed * 4 + components)
                texture = ctx.texture(SIZE, components, data, dtype=dtype)
                found.append((dtype, components, texture.read()))
                texture.release()
        return found

    emulated, expected = on_both(round_trips)
    assert [e[:2] for e in emulated] == [e[:2] for e in expected]
    for (dtype, components, got), (_, _, wanted) in zip(emulated, expected):
        assert got == wanted, (dtype, components)


@pytest.mark.gl
def test_rows_are_padded_to_the_alignment_and_viewports_write_part_of_a_level():
    def writes(ctx):
        found = []
        for alignment in (1, 2, 4, 8):
            row = 5 * 3                                   # 5 RGB8 texels: 15 bytes, padded to the alignment
            padded = (row + alignment - 1) // alignment * alignment
            texture = ctx.texture(SIZE, 3, _random_bytes(padded * 3, alignment), alignment=alignment)
            texture.write(_random_bytes(2 * 3 * 2, 9), viewport=(1, 1, 2, 2))
            texture.write(_random_bytes(3, 10), viewport=(1, 1))
            data = texture.read(alignment=alignment)
            found.append((alignment, len(data), b"".join(data[k * padded:k * padded + row] for k in range(3))))
        return found

    emulated, expected = on_both(writes)
    assert emulated == expected       # the padding bytes themselves are not compared: GL leaves them undefined


@pytest.mark.gl
def test_textures_and_samplers_start_with_moderngl_state():
    def state(ctx):
        found = []
        for dtype in ("f1", "f2", "f4", "u1", "i2", "u4"):
            texture = ctx.texture((4, 4), 2, dtype=dtype)
            found.append((dtype, texture.filter, texture.repeat_x, texture.repeat_y, texture.swizzle,
                          texture.anisotropy, texture.size, texture.width, texture.height, texture.components,
                          texture.dtype, texture.samples, texture.depth))
            texture.swizzle = "A"
            found.append(texture.swizzle)
            texture.release()
        sampler = ctx.sampler()
        found.append((sampler.filter, sampler.repeat_x, sampler.repeat_y, sampler.repeat_z, sampler.anisotropy,
                      sampler.compare_func, sampler.min_lod, sampler.max_lod, sampler.texture))
        return found

    emulated, expected = on_both(state)
    assert emulated == expected


def test_bad_input_names_the_problem():
    ctx = pipeline.create_context()
    texture = ctx.texture((4, 2), 4)
    with pytest.raises(Error, match=r"data size mismatch 31 != 32"):
        texture.write(bytes(31))
    with pytest.raises(Error, match=r"data size mismatch 40 != 32"):
        ctx.texture((5, 2), 3, bytes(40), alignment=4)
    with pytest.raises(Error, match="components must be 1, 2, 3 or 4"):
        ctx.texture((4, 2), 5)
    with pytest.raises(Error, match="dtype 'x' is not supported"):
        ctx.texture((4, 2), 4, dtype="x")
    with pytest.raises(Error, match="outside level 0"):
        texture.write(bytes(16), viewport=(3, 0, 2, 2))
    with pytest.raises(Error, match="invalid level 1"):
        texture.read(level=1)
    with pytest.raises(Error, match="not a mag filter"):
        texture.filter = (pipeline.LINEAR, pipeline.LINEAR_MIPMAP_LINEAR)
    with pytest.raises(Error, match="not a swizzle"):
        texture.swizzle = "RGBQ"
    with pytest.raises(Error, match="give True"):
        texture.repeat_x = 1
    with pytest.raises(Error, match="anisotropic filtering"):
        texture.anisotropy = 4.0
    with pytest.raises(Error, match="texture unit 192 is not one of 0 to 191"):
        texture.use(192)
    with pytest.raises(Error, match="size must be at least 1x1"):
        ctx.texture((0, 4), 4)

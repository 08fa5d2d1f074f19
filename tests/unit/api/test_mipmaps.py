"""texture.build_mipmaps makes llvmpipe's levels byte for byte (a chain of bilinear blits, each level from the
one before: notes/llvmpipe-derivatives-lod.md section 3), and keeps moderngl's bookkeeping: BASE_LEVEL and
MAX_LEVEL, the filter it sets, which levels read and write accept, and an integer texture left with one level."""
import numpy as np
import pytest

import pipeline
from pipeline import Error
from tests.helpers import on_both

SIZES = [(4, 4), (5, 3), (7, 7), (16, 1), (1, 9), (100, 37), (129, 127), (513, 2)]
CASES = [(dtype, components) for dtype in ("f1", "f2", "f4") for components in (1, 2, 3, 4)]


def _texels(dtype, shape, rng):
    """Random texels: any byte; any finite half (denormals included); floats of magnitudes 2**-40 to 2**40,
    either sign, so that no difference of two overflows."""
    if dtype == "f1":
        return rng.integers(0, 256, shape, dtype=np.uint8)
    if dtype == "f2":
        bits = rng.integers(0, 1 << 16, shape, dtype=np.uint16)
        return np.where(bits & 0x7C00 == 0x7C00, bits & 0x83FF, bits).astype(np.uint16).view(np.float16)
    magnitudes = np.exp2(rng.uniform(-40, 40, shape))
    return (magnitudes * rng.choice([-1.0, 1.0], shape)).astype(np.float32)


def _level_count(size):
    return max(size).bit_length()


def _read_levels(texture, count):
    return [texture.read(level=k) for k in range(count)]


@pytest.mark.gl
def test_every_generated_level_is_llvmpipes():
    def levels(ctx):
        rng = np.random.default_rng(7)
        found = []
        for dtype, components in CASES:
            for size in SIZES:
                base = _texels(dtype, (size[1], size[0], components), rng)
                texture = ctx.texture(size, components, base.tobytes(), dtype=dtype)
                texture.build_mipmaps()
                found.append(((dtype, components, size), _read_levels(texture, _level_count(size))))
                texture.release()
        return found

    emulated, expected = on_both(levels)
    assert [case for case, _ in emulated] == [case for case, _ in expected]
    for (case, got), (_, wanted) in zip(emulated, expected):
        for level, (got_level, wanted_level) in enumerate(zip(got, wanted)):
            assert got_level == wanted_level, (case, level)


@pytest.mark.gl
def test_a_later_base_regenerates_the_levels_above_it_from_a_written_level():
    def rebuilt(ctx):
        rng = np.random.default_rng(11)
        found = []
        for dtype in ("f1", "f2", "f4"):
            texture = ctx.texture((37, 20), 3, _texels(dtype, (20, 37, 3), rng).tobytes(), dtype=dtype)
            texture.filter = (pipeline.NEAREST, pipeline.NEAREST)
            texture.build_mipmaps()
            texture.write(_texels(dtype, (10, 18, 3), rng).tobytes(), level=1)
            texture.build_mipmaps(base=1)
            found.append((dtype, texture.filter, _read_levels(texture, _level_count((37, 20)))))
            texture.release()
        return found

    emulated, expected = on_both(rebuilt)
    assert emulated == expected
    assert all(found[1] == (pipeline.LINEAR_MIPMAP_LINEAR, pipeline.LINEAR) for found in emulated)


@pytest.mark.gl
def test_max_level_stops_the_chain_and_limits_the_levels_read_and_written():
    def limited(ctx):
        found = []
        base = np.random.default_rng(3).integers(0, 256, (12, 16, 4), dtype=np.uint8)
        texture = ctx.texture((16, 12), 4, base.tobytes())
        texture.build_mipmaps(0, 0)                      # BASE_LEVEL >= MAX_LEVEL: nothing to generate
        for call in (lambda: texture.read(level=1), lambda: texture.write(bytes(96), level=1)):
            try:
                call()
                found.append("accepted")
            except Exception as error:                   # pipeline.Error or moderngl.Error
                found.append("invalid level" in str(error))
        texture.build_mipmaps(0, 2)
        found.append(_read_levels(texture, 3))
        try:
            texture.read(level=3)
        except Exception as error:
            found.append("invalid level" in str(error))
        texture.build_mipmaps(base=2)                    # levels 3 and 4 from level 2
        found.append(_read_levels(texture, 5))
        return found

    emulated, expected = on_both(limited)
    assert emulated == expected
    assert emulated[:2] == [True, True] and emulated[3] is True


@pytest.mark.gl
def test_moderngls_errors_for_levels_and_bases_it_has_not_recorded():
    def errors(ctx):
        found = []
        texture = ctx.texture((8, 8), 4)
        for call in (lambda: texture.build_mipmaps(base=1), lambda: texture.read(level=1),
                     lambda: texture.write(bytes(64), level=1)):
            try:
                call()
                found.append("accepted")
            except Exception as error:
                found.append(str(error).split(": ")[-1].split(" ")[:2])
        return found

    emulated, expected = on_both(errors)
    assert expected == [["invalid", "base"], ["invalid", "level"], ["invalid", "level"]]
    assert [found[:2] for found in emulated] == expected


@pytest.mark.gl
def test_an_integer_texture_keeps_one_level_and_gets_the_mipmap_filter():
    def integer(ctx):
        found = []
        for dtype, storage in (("u1", np.uint8), ("i2", np.int16), ("u4", np.uint32)):
            data = np.arange(8 * 8 * 2).astype(storage).tobytes()
            texture = ctx.texture((8, 8), 2, data, dtype=dtype)
            texture.build_mipmaps()
            found.append((dtype, texture.filter, texture.read() == data))
            texture.release()
        return found

    emulated, expected = on_both(integer)
    assert emulated == expected
    assert all(found[1] == (pipeline.LINEAR_MIPMAP_LINEAR, pipeline.LINEAR) for found in emulated)
    texture = pipeline.create_context().texture((8, 8), 2, dtype="u1")
    texture.build_mipmaps()
    with pytest.raises(Error, match="level 1 does not exist"):   # GL has no image there: moderngl reads garbage
        texture.read(level=1)


def test_levels_have_floor_halved_sizes_and_generated_levels_can_be_rewritten():
    texture = pipeline.create_context().texture((100, 37), 1)
    texture.build_mipmaps()
    sizes = [len(texture.read(level=k)) for k in range(_level_count((100, 37)))]
    assert sizes == [100 * 37, 50 * 18, 25 * 9, 12 * 4, 6 * 2, 3 * 1, 1 * 1]
    texture.write(bytes(range(3)), level=5)
    assert texture.read(level=5) == bytes(range(3))
    with pytest.raises(Error, match="level 7 does not exist"):
        texture.read(level=7)

"""build_mipmaps on cube maps, 2D arrays and 3D textures makes llvmpipe's levels byte for byte: each face or
layer with the 2D blit chain, a 3D level with one trilinear blit per slice (notes/llvmpipe-sampling-cube-array-
3d-shadow.md sections 1.7, 3, 4). moderngl reads these only at level 0, so OpenGL's levels are read with
glGetTexImage."""
import ctypes

import numpy as np
import pytest

from pipeline.tools.scene import is_emulator
from tests.helpers import on_both
from tests.unit.api.test_mipmaps import _texels

_GL_TYPE = {"f1": 0x1401, "f2": 0x140B, "f4": 0x1406}            # UNSIGNED_BYTE, HALF_FLOAT, FLOAT
_GL_FORMAT = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}        # RED, RG, RGB, RGBA
_CUBE, _ARRAY, _3D = 0x8513, 0x8C1A, 0x806F
_ITEM = {"f1": 1, "f2": 2, "f4": 4}


def _gl():
    for name in ("libOpenGL.so.0", "libGL.so.1"):
        try:
            library = ctypes.CDLL(name)
            break
        except OSError:
            pass
    library.glGetTexImage.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
    return library


def _level_bytes(texture, target, level, shape, dtype, components):
    """One level's texels (every face, layer or slice), tightly packed: the emulator's storage, or OpenGL's
    through glGetTexImage (pack alignment 1, as moderngl's read with alignment=1 leaves it)."""
    if is_emulator(texture.ctx):
        return texture._levels[level].tobytes()
    gl = _gl()
    texture.read(*((0,) if target == _CUBE else ()))         # binds it on unit 31 with pack alignment 1
    faces = [0x8515 + face for face in range(6)] if target == _CUBE else [target]
    found = []
    for image in faces:
        buffer = np.zeros(int(np.prod(shape)) // len(faces) * _ITEM[dtype], np.uint8)
        gl.glGetTexImage(image, level, _GL_FORMAT[components], _GL_TYPE[dtype], buffer.ctypes.data)
        found.append(buffer.tobytes())
    return b"".join(found)


def _levels(texture, target, size, dtype, components, count=None):
    width, height, depth = size
    layered = {_CUBE: 6, _ARRAY: depth, _3D: None}[target]
    count = count or max(width, height, depth if target == _3D else 1).bit_length()
    found = []
    for level in range(count):
        w, h = max(width >> level, 1), max(height >> level, 1)
        d = layered if layered is not None else max(depth >> level, 1)
        found.append(_level_bytes(texture, target, level, (d, h, w, components), dtype, components))
    return found


CUBES = [1, 2, 5, 8, 13]
ARRAYS = [(5, 3, 2), (8, 8, 3), (17, 9, 2), (1, 6, 3)]
VOLUMES = [(5, 3, 5), (8, 8, 4), (3, 7, 2), (1, 1, 6), (4, 4, 9)]


@pytest.mark.gl
@pytest.mark.parametrize("dtype", ["f1", "f2", "f4"])
def test_every_level_of_cubes_arrays_and_3d_textures_is_llvmpipes(dtype):
    def levels(ctx):
        rng = np.random.default_rng(5)
        found = []
        for components in (1, 3, 4):
            for n in CUBES:
                cube = ctx.texture_cube((n, n), components, _texels(dtype, (6, n, n, components), rng).tobytes(),
                                        dtype=dtype)
                cube.build_mipmaps()
                found.append((("cube", n, components), _levels(cube, _CUBE, (n, n, 6), dtype, components)))
            for size in ARRAYS:
                data = _texels(dtype, (size[2], size[1], size[0], components), rng)
                array = ctx.texture_array(size, components, data.tobytes(), dtype=dtype)
                array.build_mipmaps()
                found.append((("array", size, components), _levels(array, _ARRAY, size, dtype, components)))
            for size in VOLUMES:
                data = _texels(dtype, (size[2], size[1], size[0], components), rng)
                volume = ctx.texture3d(size, components, data.tobytes(), dtype=dtype)
                volume.build_mipmaps()
                found.append((("3d", size, components), _levels(volume, _3D, size, dtype, components)))
        return found

    emulated, expected = on_both(levels)
    assert [case for case, _ in emulated] == [case for case, _ in expected]
    for (case, got), (_, wanted) in zip(emulated, expected):
        assert len(got) == len(wanted), case
        for level, (got_level, wanted_level) in enumerate(zip(got, wanted)):
            assert got_level == wanted_level, (case, level)


@pytest.mark.gl
def test_max_level_stops_the_chain_and_base_level_zero_reads_level_zero():
    def limited(ctx):
        rng = np.random.default_rng(6)
        volume = ctx.texture3d((8, 4, 8), 4, _texels("f1", (8, 4, 8, 4), rng).tobytes())
        volume.build_mipmaps(0, 2)
        cube = ctx.texture_cube((8, 8), 2, _texels("f4", (6, 8, 8, 2), rng).tobytes(), dtype="f4")
        cube.build_mipmaps(0, 1)
        return (volume.filter, cube.filter, _levels(volume, _3D, (8, 4, 8), "f1", 4, 3),
                _levels(cube, _CUBE, (8, 8, 6), "f4", 2, 2), volume.read(), cube.read(1))

    emulated, expected = on_both(limited)
    assert emulated == expected

"""ctx.texture_cube, texture_array, texture3d and depth_texture behave as moderngl's: the bytes written (faces,
layers, slices, viewports, alignments, dtypes) and read back, the state each starts with, Z24 depth upload and
read-back, a depth texture (and a colour texture) as a framebuffer's attachment; and the errors for bad input."""
import moderngl
import numpy as np
import pytest

import pipeline
from pipeline import Error
from pipeline.sampling import texel_formats
from pipeline.sampling import texture_state as ts
from pipeline.tools.scene import library_program
from tests.helpers import on_both

DTYPES = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}


def _texels(dtype, count, rng):
    """Random texels: any byte, any finite half, floats of any sign and size (no NaN: GL keeps a NaN's bits
    but comparing bytes then needs no special case)."""
    if dtype == "f1":
        return rng.integers(0, 256, count, dtype=np.uint8)
    if dtype == "f2":
        bits = rng.integers(0, 1 << 16, count, dtype=np.uint16)
        return np.where(bits & 0x7C00 == 0x7C00, bits & 0x83FF, bits).astype(np.uint16).view(np.float16)
    return (np.exp2(rng.uniform(-30, 30, count)) * rng.choice([-1.0, 1.0], count)).astype(np.float32)


def _padded(texels, row, alignment):
    """The rows of `texels` (bytes) `row` bytes long, each padded to `alignment` with 0xEE."""
    raw = np.frombuffer(texels.tobytes(), np.uint8).reshape(-1, row)
    padded = (row + alignment - 1) // alignment * alignment
    return np.concatenate([raw, np.full((raw.shape[0], padded - row), 0xEE, np.uint8)], 1).tobytes()


def _unpadded(data, row, alignment):
    """The texel bytes of rows padded to `alignment` (GL leaves the padding bytes undefined)."""
    padded = (row + alignment - 1) // alignment * alignment
    return np.frombuffer(data, np.uint8).reshape(-1, padded)[:, :row].tobytes()


@pytest.mark.gl
def test_cube_faces_written_and_read_back_as_in_moderngl():
    def round_trips(ctx):
        rng = np.random.default_rng(1)
        found = []
        for dtype in DTYPES:
            for components, alignment in ((1, 1), (2, 4), (3, 8), (4, 2), (3, 1)):
                size = 5
                row = size * components * np.dtype(DTYPES[dtype]).itemsize
                cube = ctx.texture_cube((size, size), components, _padded(_texels(dtype, 6 * size * size *
                                                                                  components, rng), row, alignment),
                                        alignment=alignment, dtype=dtype)
                cube.write(3, _texels(dtype, 2 * 3 * components, rng).tobytes(), viewport=(1, 2, 2, 3))
                cube.write(5, _texels(dtype, 2 * 2 * components, rng).tobytes(), viewport=(2, 2))
                wrow = 4 * components * np.dtype(DTYPES[dtype]).itemsize
                cube.write(0, _padded(_texels(dtype, 4 * 2 * components, rng), wrow, alignment),
                           viewport=(1, 0, 4, 2), alignment=alignment)
                faces = [_unpadded(cube.read(face, alignment=alignment), row, alignment) for face in range(6)]
                into = bytearray(len(cube.read(4)) + 3)
                cube.read_into(into, 4, write_offset=3)
                found.append((dtype, components, alignment, faces, bytes(into[3:])))
                cube.release()
        return found

    emulated, expected = on_both(round_trips)
    assert emulated == expected


@pytest.mark.gl
def test_array_layers_written_and_read_back_as_in_moderngl():
    def round_trips(ctx):
        rng = np.random.default_rng(2)
        found = []
        for dtype in DTYPES:
            for components, alignment in ((1, 1), (2, 8), (3, 4), (4, 1)):
                width, height, layers = 5, 3, 4
                row = width * components * np.dtype(DTYPES[dtype]).itemsize
                array = ctx.texture_array((width, height, layers), components, _padded(
                    _texels(dtype, width * height * layers * components, rng), row, alignment), alignment=alignment,
                    dtype=dtype)
                array.write(_texels(dtype, 2 * 2 * 3 * components, rng).tobytes(), viewport=(1, 1, 1, 2, 2, 3))
                array.write(_texels(dtype, 3 * 1 * 2 * components, rng).tobytes(), viewport=(3, 1, 2))
                into = bytearray(len(array.read()))
                array.read_into(into)
                found.append((dtype, components, alignment, _unpadded(array.read(alignment), row, alignment),
                              bytes(into), array.size, array.layers))
                array.release()
        return found

    emulated, expected = on_both(round_trips)
    assert emulated == expected


@pytest.mark.gl
def test_3d_slices_written_and_read_back_as_in_moderngl():
    def round_trips(ctx):
        rng = np.random.default_rng(3)
        found = []
        for dtype in DTYPES:
            for components, alignment in ((1, 2), (2, 1), (3, 8), (4, 4)):
                width, height, depth = 3, 4, 5
                row = width * components * np.dtype(DTYPES[dtype]).itemsize
                volume = ctx.texture3d((width, height, depth), components, _padded(
                    _texels(dtype, width * height * depth * components, rng), row, alignment), alignment=alignment,
                    dtype=dtype)
                volume.write(_texels(dtype, 2 * 3 * 2 * components, rng).tobytes(), viewport=(1, 0, 3, 2, 3, 2))
                volume.write(_texels(dtype, 1 * 2 * 4 * components, rng).tobytes(), viewport=(1, 2, 4))
                found.append((dtype, components, alignment, _unpadded(volume.read(alignment), row, alignment),
                              volume.size, volume.depth))
                volume.release()
        return found

    emulated, expected = on_both(round_trips)
    assert emulated == expected


@pytest.mark.gl
def test_a_samplers_compare_func_is_moderngls():
    def reported(ctx):
        sampler = ctx.sampler()
        found = [sampler.compare_func]
        for func in ("<=", "<", ">=", ">", "==", "!=", "0", "1", "", "xyz", "?"):
            sampler.compare_func = func
            found.append(sampler.compare_func)
        return found

    emulated, expected = on_both(reported)
    assert emulated == expected
    sampler = pipeline.create_context().sampler(compare_func=">=")
    assert sampler._compare == ts.GEQUAL
    sampler.compare_func = ""
    assert sampler._compare == ts.NO_COMPARE
    with pytest.raises(Error, match="invalid compare function"):
        sampler.compare_func = None


def _state(texture, names):
    return {name: getattr(texture, name) for name in names}


@pytest.mark.gl
def test_they_start_with_moderngls_state():
    def states(ctx):
        cube = ctx.texture_cube((2, 2), 3)
        icube = ctx.texture_cube((2, 2), 1, dtype="u2")
        array = ctx.texture_array((2, 3, 4), 4, dtype="f2")
        iarray = ctx.texture_array((2, 3, 4), 2, dtype="i4")
        volume = ctx.texture3d((2, 3, 4), 2, dtype="f4")
        ivolume = ctx.texture3d((2, 3, 4), 2, dtype="u1")
        depth = ctx.depth_texture((3, 2))
        found = [_state(t, ("filter", "swizzle", "anisotropy", "size", "components", "dtype")) for t in (cube, icube)]
        found += [_state(t, ("filter", "swizzle", "anisotropy", "repeat_x", "repeat_y", "size", "layers", "width",
                             "height", "components", "dtype")) for t in (array, iarray)]
        found += [_state(t, ("filter", "swizzle", "repeat_x", "repeat_y", "repeat_z", "size", "width", "height",
                             "depth", "components", "dtype")) for t in (volume, ivolume)]
        found.append(_state(depth, ("filter", "repeat_x", "repeat_y", "compare_func", "components", "dtype",
                                    "depth", "size", "width", "height", "samples")))
        found.append((hasattr(cube, "width"), hasattr(array, "repeat_z"), hasattr(volume, "anisotropy")))
        cube.build_mipmaps()
        array.build_mipmaps()
        volume.build_mipmaps()
        found.append([t.filter for t in (cube, array, volume)])
        for func in ("<", ">=", ">", "==", "!=", "0", "1", "<="):
            depth.compare_func = func
            found.append(depth.compare_func)
        depth.repeat_x = True
        depth.filter = (moderngl.NEAREST, moderngl.NEAREST)
        found.append((depth.repeat_x, depth.repeat_y, depth.filter))
        return found

    emulated, expected = on_both(states)
    assert emulated == expected


def test_what_the_sampling_code_reads():
    ctx = pipeline.create_context()
    cube, array, volume = ctx.texture_cube((4, 4), 4), ctx.texture_array((4, 2, 3), 1), ctx.texture3d((4, 2, 3), 2)
    depth, flat = ctx.depth_texture((4, 2)), ctx.texture((4, 2), 3)
    assert [t._target for t in (flat, cube, array, volume, depth)] == [ts.TEXTURE_2D, ts.TEXTURE_CUBE,
                                                                        ts.TEXTURE_2D_ARRAY, ts.TEXTURE_3D,
                                                                        ts.TEXTURE_2D]
    assert [t._levels[0].shape for t in (flat, cube, array, volume, depth)] == [(2, 4, 3), (6, 4, 4, 4), (3, 2, 4, 1),
                                                                                 (3, 2, 4, 2), (2, 4, 1)]
    assert depth._levels[0].dtype == np.uint32 and depth._format.kind == texel_formats.DEPTH24
    assert depth._wraps() == (ts.REPEAT,) * 3 and (depth.repeat_x, depth.repeat_y) == (False, False)
    volume.repeat_z = False
    assert volume._wraps() == (ts.REPEAT, ts.REPEAT, ts.CLAMP_TO_EDGE)
    assert [t.compare_func for t in (flat, cube, array, volume, depth)] == ["", "", "", "", "<="]
    depth.compare_func = ""
    assert depth.compare_func == "" and depth._compare == ts.NO_COMPARE
    depth.compare_func = ">"
    assert depth._compare == ts.GREATER
    for texture in (cube, array, volume, depth):
        version = texture.version
        texture.filter = (pipeline.NEAREST, pipeline.LINEAR)
        assert texture.version == version + 1 and ctx._textures[31] is texture
        texture.use(3)
        assert ctx._textures[3] is texture
        texture.release()
        assert texture not in ctx._textures.values()
    volume.build_mipmaps()
    assert [level.shape for level in volume._levels] == [(3, 2, 4, 2), (1, 1, 2, 2), (1, 1, 1, 2)]
    assert (volume._base_level, volume._gl_max_level) == (0, 1000)


# depths: the ends, out of range, NaN and infinities, and values beside k / 16777215 (where truncation of the
# float32 product and rounding differ)
_EDGES = np.array([0.0, -0.0, 1.0, 0.25, 0.5, 0.75, -1.0, 2.0, 1e30, -1e-30, 1e-30, np.nan, -np.nan, np.inf, -np.inf,
                   1.0 - 2 ** -24, 2 ** -24, 3e-8, 6e-8, 1e-7], np.float32)


def _depths(count, rng):
    k = rng.integers(0, 1 << 24, count)
    near = (k / 16777215.0).astype(np.float32)
    steps = rng.integers(-2, 3, count).astype(np.int32)
    near = (near.view(np.int32) + steps * (near > 0)).view(np.float32)
    return np.concatenate([_EDGES, near, rng.random(count).astype(np.float32)])


@pytest.mark.gl
def test_depth_texels_are_stored_as_z24_and_read_back_as_in_moderngl():
    def depths(ctx):
        rng = np.random.default_rng(4)
        values = _depths(2000, rng)[:2020]
        found = []
        texture = ctx.depth_texture((101, 20), values.tobytes(), alignment=1)
        found.append(texture.read())
        texture.write(np.full(6, 0.3, np.float32).tobytes(), viewport=(7, 3, 3, 2))
        texture.write(values[:12].tobytes(), viewport=(4, 3))
        found.append(texture.read())
        # the default alignment 4 for the data at creation, and read with alignment 8 (3 depths: 12 -> 16)
        small = ctx.depth_texture((3, 2), values[20:26].tobytes())
        found.append(_unpadded(small.read(alignment=8), 12, 8))
        into = bytearray(30)
        small.read_into(into, write_offset=6)
        found.append(bytes(into[6:]))
        return found

    emulated, expected = on_both(depths)
    assert emulated == expected


@pytest.mark.gl
def test_depth_cube_faces_are_stored_as_z24_and_read_back_as_in_moderngl():
    def depths(ctx):
        rng = np.random.default_rng(8)
        values = _depths(500, rng)[:6 * 9 * 9]
        cube = ctx.depth_texture_cube((9, 9), values.tobytes())
        found = [cube.filter, cube.compare_func, cube.depth, cube.components, cube.dtype, cube.size]
        cube.write(2, np.full(6, 0.3, np.float32).tobytes(), viewport=(4, 5, 3, 2))
        found += [cube.read(face) for face in range(6)]
        cube.compare_func = ">"
        found.append(cube.compare_func)
        return found

    emulated, expected = on_both(depths)
    assert emulated == expected
    cube = pipeline.create_context().depth_texture_cube((2, 2))
    assert cube._compare == ts.NO_COMPARE and cube._target == ts.TEXTURE_CUBE   # moderngl sets no comparison
    cube.compare_func = "<"
    assert cube._compare == ts.LESS and cube._levels[0].shape == (6, 2, 2, 1)


def _scene(ctx, fbo):
    """Two overlapping triangles with different depths, drawn with the depth test and depth writes."""
    prog = library_program(ctx, "clip_space")
    data = np.array([[-1, -1, -0.5, 1, 1, 0, 0], [1, -1, 0.25, 1, 1, 0, 0], [-1, 1, 0.9, 1, 1, 0, 0],
                     [-1, -0.5, 0.8, 1, 0, 1, 0], [1, 1, -0.9, 1, 0, 1, 0], [0.2, -1, 0.1, 1, 0, 1, 0]], "f4")
    vao = ctx.vertex_array(prog, [(ctx.buffer(data.tobytes()), "4f 3f", "in_pos", "in_color")])
    fbo.use()
    fbo.clear(0.1, 0.2, 0.3, 1.0, depth=0.75)
    ctx.enable(moderngl.DEPTH_TEST)
    vao.render()
    ctx.disable(moderngl.DEPTH_TEST)


@pytest.mark.gl
def test_a_depth_texture_is_drawn_into_as_a_framebuffers_depth_attachment():
    def drawn(ctx):
        found = []
        depth = ctx.depth_texture((13, 9))
        colour = ctx.texture((13, 9), 4)
        fbo = ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)
        _scene(ctx, fbo)
        found += [depth.read(), colour.read(), fbo.read(components=4), fbo.read(attachment=-1, components=1, dtype="f4")]
        shadow = ctx.depth_texture((13, 9))
        _scene(ctx, ctx.framebuffer(depth_attachment=shadow))                # depth only, as for a shadow map
        found.append(shadow.read())
        fbo.use()
        fbo.clear(depth=0.5, viewport=(2, 1, 4, 3))
        found.append(depth.read())
        return found

    emulated, expected = on_both(drawn)
    assert emulated == expected


def test_draws_and_clears_bump_the_attached_textures_version():
    ctx = pipeline.create_context()
    depth, colour = ctx.depth_texture((4, 4)), ctx.texture((4, 4), 4)
    fbo = ctx.framebuffer(colour, depth)
    assert depth.array.base is not None and np.shares_memory(depth.array, depth._levels[0])
    assert np.shares_memory(colour.array, colour._levels[0])
    before = depth.version, colour.version
    _scene(ctx, fbo)
    assert depth.version > before[0] and colour.version > before[1]
    assert depth._levels[0].min() < texel_formats.Z24_MAX


def test_bad_input_names_the_problem():
    ctx = pipeline.create_context()
    cube = ctx.texture_cube((2, 2), 4)
    with pytest.raises(Error, match="data size mismatch 95 != 96"):
        ctx.texture_cube((2, 2), 4, bytes(95))
    with pytest.raises(Error, match="data size mismatch 16 != 8"):
        cube.write(0, bytes(16), viewport=(1, 2))
    with pytest.raises(Error, match="the face must be 0, 1, 2, 3, 4 or 5"):
        cube.write(6, bytes(16))
    with pytest.raises(Error, match="the face must be"):
        cube.read(-1)
    with pytest.raises(Error, match="outside the 2x2 face"):
        cube.write(1, bytes(8), viewport=(1, 1, 2, 1))
    with pytest.raises(Error, match="faces must be square"):
        ctx.texture_cube((2, 3), 4)
    with pytest.raises(Error, match="only depth textures have compare_func"):
        cube.compare_func = "<="
    with pytest.raises(Error, match="anisotropic filtering"):
        cube.anisotropy = 4.0
    array = ctx.texture_array((2, 2, 3), 1)
    with pytest.raises(Error, match="wrong values in the viewport"):
        array.write(bytes(4), viewport=(0, 0, 2, 2))
    with pytest.raises(Error, match="outside the 2x2x3 image"):
        array.write(bytes(4), viewport=(0, 0, 2, 1, 1, 2))
    with pytest.raises(Error, match="data size mismatch 11 != 12"):
        array.write(bytes(11))
    with pytest.raises(Error, match="give True"):
        array.repeat_x = 1
    with pytest.raises(Error, match="at least 1x1 with 1 layer"):
        ctx.texture_array((2, 2, 0), 1)
    volume = ctx.texture3d((2, 2, 2), 2, dtype="f2")
    with pytest.raises(Error, match="data size mismatch 31 != 32"):
        volume.write(bytes(31))
    with pytest.raises(Error, match="outside the 2x2x2 image"):
        volume.write(bytes(4), viewport=(0, 0, 2, 1, 1, 1))
    with pytest.raises(Error, match="alignment must be 1, 2, 4 or 8"):
        volume.read(alignment=3)
    with pytest.raises(Error, match="dtype 'f8' is not supported"):
        ctx.texture3d((2, 2, 2), 1, dtype="f8")
    with pytest.raises(Error, match="invalid base 1"):
        volume.build_mipmaps(base=1)
    depth = ctx.depth_texture((3, 2))
    with pytest.raises(Error, match="data size mismatch 24 != 32"):
        ctx.depth_texture((3, 2), bytes(24), alignment=8)   # rows of 12 bytes padded to 16
    with pytest.raises(Error, match="data size mismatch 23 != 24"):
        depth.write(bytes(23))
    with pytest.raises(Error, match="give a string"):
        depth.compare_func = None
    with pytest.raises(Error, match="cannot set swizzle for depth textures"):
        depth.swizzle = "RRRR"
    with pytest.raises(Error, match="not supported"):
        depth.build_mipmaps()
    with pytest.raises(Error, match="data size mismatch 216 != 288"):
        ctx.depth_texture_cube((3, 3), bytes(216), alignment=8)
    with pytest.raises(Error, match="cannot set swizzle for depth textures"):
        ctx.depth_texture_cube((3, 3)).swizzle = "R"
    with pytest.raises(Error, match="colour attachment 0 must be a colour renderbuffer or a 2D texture"):
        ctx.framebuffer([depth])
    with pytest.raises(Error, match="the depth attachment must be"):
        ctx.framebuffer([ctx.texture((3, 2), 4)], ctx.texture((3, 2), 4))
    with pytest.raises(Error, match="sizes differ"):
        ctx.framebuffer([ctx.texture((3, 3), 4)], depth)

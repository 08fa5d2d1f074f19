"""pipeline.mesh: meshes written by trimesh in each format, loaded back, and drawn with the library's lit
shader by both pipelines."""
import numpy as np
import pytest
import trimesh

import pipeline
from pipeline.tools.scene import library_program
from pipeline.transforms import column_major, look_at, perspective
from tests.helpers import on_both

FORMATS = ("obj", "ply", "stl", "glb")
SIZE = (48, 40)


@pytest.fixture(scope="module")
def sphere():
    mesh = trimesh.creation.icosphere(subdivisions=2)
    mesh.visual = trimesh.visual.TextureVisuals(uv=mesh.vertices[:, :2] * 0.5 + 0.5)
    return mesh


def written(sphere, folder, extension):
    path = folder / f"sphere.{extension}"
    sphere.export(path)
    return path


@pytest.mark.parametrize("extension", FORMATS)
def test_a_written_mesh_loads_back_as_its_triangles(sphere, tmp_path, extension):
    mesh = pipeline.mesh.load(written(sphere, tmp_path, extension))
    triangles = mesh.positions[mesh.indices].reshape(-1, 3, 3)
    assert mesh.triangles == len(sphere.faces) and mesh.indices.dtype == np.uint32
    # the same triangles, corner for corner (STL keeps no shared vertices; OBJ stores 8 decimals)
    np.testing.assert_allclose(triangles, sphere.vertices[sphere.faces], atol=1e-7)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-6)
    if extension == "stl":
        assert mesh.uvs is None   # STL has no texture coordinates
    else:
        np.testing.assert_allclose(mesh.uvs[mesh.indices].reshape(-1, 3, 2),
                                   sphere.visual.uv[sphere.faces], atol=1e-6)


def draw_lit(ctx, mesh):
    fbo = ctx.simple_framebuffer(SIZE)
    fbo.use()
    fbo.clear()
    ctx.enable(pipeline.DEPTH_TEST if isinstance(ctx, pipeline.Context) else ctx.DEPTH_TEST)
    prog = library_program(ctx, "lit")
    prog["light_dir"].value = (0.48, 0.64, 0.6)
    prog["eye_pos"].value = (0.0, 0.0, 3.0)
    prog["ambient"].value = 0.2
    prog["shininess"].value = 20.0
    prog["mvp"].write(column_major(perspective(50.0, SIZE[0] / SIZE[1], 1.0, 10.0) @ look_at((0, 0, 3), (0, 0, 0))))
    prog["model"].write(column_major(np.identity(4)))
    prog["normal_matrix"].write(column_major(np.identity(3)))
    colours = np.tile((0.3, 0.6, 0.9), (len(mesh.positions), 1)).astype(np.float32)
    vbo = ctx.buffer(np.hstack([mesh.positions, mesh.normals, colours]).astype("f4").tobytes())
    ctx.vertex_array(prog, [(vbo, "3f 3f 3f", "in_pos", "in_normal", "in_color")],
                     index_buffer=ctx.buffer(mesh.indices.tobytes())).render()
    return fbo.read(components=4)


@pytest.mark.gl
@pytest.mark.parametrize("extension", FORMATS)
def test_a_loaded_mesh_is_drawn_as_opengl_draws_it(sphere, tmp_path, extension):
    mesh = pipeline.mesh.load(written(sphere, tmp_path, extension))
    emulated, expected = on_both(lambda ctx: draw_lit(ctx, mesh))
    assert emulated == expected
    assert len(set(np.frombuffer(emulated, np.uint8).reshape(-1, 4)[:, 2])) > 20   # lit, not flat


def test_mesh_mistakes_are_named(sphere, tmp_path):
    with pytest.raises(FileNotFoundError, match="mesh file not found"):
        pipeline.mesh.load(tmp_path / "missing.obj")
    text = tmp_path / "notes.txt"
    text.write_text("not a mesh")
    with pytest.raises(ValueError, match="not a mesh trimesh can read"):
        pipeline.mesh.load(text)
    mesh = pipeline.mesh.load(written(sphere, tmp_path, "stl"))
    with pytest.raises(ValueError, match="has no uvs"):
        mesh.interleaved("positions", "uvs")
    with pytest.raises(ValueError, match="no per-vertex array 'colour'"):
        mesh.interleaved("colour")
    assert len(mesh.interleaved("positions", "normals")) == len(mesh.positions) * 24

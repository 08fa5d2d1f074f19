"""Triangle meshes from files (OBJ, PLY, STL, glTF/GLB, and whatever else trimesh reads), as the arrays a
vertex array takes:

    mesh = pipeline.mesh.load("bunny.obj")
    vbo = ctx.buffer(mesh.interleaved("positions", "normals"))
    ibo = ctx.buffer(mesh.indices)
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_normal")], index_buffer=ibo)

The same code runs on moderngl. Vertices are the file's own (nothing merged or reordered: trimesh's
process=False), so indices index what the file holds; a file of several meshes (a glTF scene) becomes one,
each part placed by its node's transform."""
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["Mesh", "load"]


@dataclass(frozen=True)
class Mesh:
    """positions and normals (N, 3) float32, uvs (N, 2) float32 or None, indices (3T,) uint32 (CCW triangles)."""
    positions: np.ndarray
    normals: np.ndarray
    uvs: object
    indices: np.ndarray

    @property
    def triangles(self):
        return len(self.indices) // 3

    def interleaved(self, *names):
        """The named per-vertex arrays ("positions", "normals", "uvs") side by side, as float32 bytes."""
        arrays = []
        for name in names:
            if name not in ("positions", "normals", "uvs"):
                raise ValueError(f"Mesh.interleaved: no per-vertex array {name!r} (positions, normals, uvs)")
            array = getattr(self, name)
            if array is None:
                raise ValueError(f"Mesh.interleaved: this mesh has no {name} (its file gives none)")
            arrays.append(array)
        return np.hstack(arrays).astype(np.float32).tobytes()

    def fitted(self, size=2.0):
        """The mesh moved to be centred on the origin and scaled so that its largest side is `size`."""
        low, high = self.positions.min(axis=0), self.positions.max(axis=0)
        scale = np.float32(size / max(float((high - low).max()), 1e-30))
        positions = ((self.positions - (low + high) / 2) * scale).astype(np.float32)
        return Mesh(positions, self.normals, self.uvs, self.indices)


def load(path):
    """The triangle mesh in the file at `path` (any format trimesh reads, told by its extension)."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mesh file not found: {path}")
    trimesh_log = logging.getLogger("trimesh")
    level = trimesh_log.level
    trimesh_log.setLevel(logging.ERROR)  # without scipy, trimesh logs each fallback to its own loops
    try:
        try:
            loaded = trimesh.load(str(path), process=False, force="mesh")
        except Exception as error:   # trimesh's own errors are of many kinds; name the file
            raise ValueError(f"{path}: not a mesh trimesh can read ({type(error).__name__}: {error})") from None
        if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
            raise ValueError(f"{path}: holds no triangles")
        normals = np.asarray(loaded.vertex_normals, np.float32)  # a file without them: angle-weighted ones
    finally:
        trimesh_log.setLevel(level)
    uvs = getattr(loaded.visual, "uv", None)
    return Mesh(positions=np.asarray(loaded.vertices, np.float32), normals=normals,
                uvs=None if uvs is None or len(uvs) != len(loaded.vertices) else np.asarray(uvs, np.float32),
                indices=np.asarray(loaded.faces, np.uint32).reshape(-1))

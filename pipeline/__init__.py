"""A GPU-style programmable graphics pipeline emulated on the CPU, checked pixel for pixel against Mesa's
llvmpipe. `pipeline.create_context()` returns a context whose API mirrors moderngl's.

The package, by concern: api/ (the moderngl surface), geometry/, raster/, fragment/ (the stages),
sampling/ (texture lookups), shading/ and glsl (the shader dialect), compiler/ and kernels/ (Python shaders to
compiled stage loops),
draw (one draw through the stages), state (the fixed-function state), history (pixel history), mesh (meshes
from files), tools/ (reference OpenGL, scenes, compare, explain, fuzz)."""
# the context and its errors
from .api.context import Context, create_context
from .api.errors import Error
from .compiler.errors import ShaderCompileError
# meshes from files (pipeline.mesh.load)
from . import mesh
# one Python source for both pipelines: its GLSL translation
from .compiler.glsl_writer import glsl_source
# moderngl's constants
from .api.constants import (ADDITIVE_BLENDING, BLEND, CULL_FACE, DEFAULT_BLENDING, DEPTH_TEST, DST_ALPHA, DST_COLOR,
                            FIRST_VERTEX_CONVENTION, FUNC_ADD, FUNC_REVERSE_SUBTRACT, FUNC_SUBTRACT,
                            LAST_VERTEX_CONVENTION, LINE_LOOP, LINE_STRIP, LINE_STRIP_ADJACENCY, LINEAR,
                            LINEAR_MIPMAP_LINEAR, LINES_ADJACENCY, TRIANGLE_STRIP_ADJACENCY, TRIANGLES_ADJACENCY,
                            LINEAR_MIPMAP_NEAREST, LINES, MAX, MIN, NEAREST, NEAREST_MIPMAP_LINEAR,
                            NEAREST_MIPMAP_NEAREST, NOTHING, ONE, ONE_MINUS_DST_ALPHA, ONE_MINUS_DST_COLOR,
                            ONE_MINUS_SRC_ALPHA, ONE_MINUS_SRC_COLOR, POINTS, PREMULTIPLIED_ALPHA, PROGRAM_POINT_SIZE,
                            RASTERIZER_DISCARD, SRC_ALPHA, SRC_COLOR, TRIANGLE_FAN, TRIANGLE_STRIP, TRIANGLES, ZERO)
# how many threads the stage loops use
from .kernels.jit import threads

__all__ = ["create_context", "Context", "Error", "ShaderCompileError", "glsl_source", "threads", "NOTHING", "BLEND", "DEPTH_TEST",
           "CULL_FACE", "RASTERIZER_DISCARD", "PROGRAM_POINT_SIZE", "POINTS", "LINES", "LINE_LOOP", "LINE_STRIP",
           "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN", "LINES_ADJACENCY", "LINE_STRIP_ADJACENCY",
           "TRIANGLES_ADJACENCY", "TRIANGLE_STRIP_ADJACENCY", "NEAREST", "LINEAR", "NEAREST_MIPMAP_NEAREST",
           "LINEAR_MIPMAP_NEAREST", "NEAREST_MIPMAP_LINEAR", "LINEAR_MIPMAP_LINEAR"]

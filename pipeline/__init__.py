"""A GPU-style programmable graphics pipeline emulated on the CPU, checked pixel for pixel against Mesa's
llvmpipe. `pipeline.create_context()` returns a context whose API mirrors moderngl's."""
from .context import (BLEND, CULL_FACE, DEPTH_TEST, LINE_LOOP, LINE_STRIP, LINES, NOTHING, POINTS,
                      PROGRAM_POINT_SIZE, RASTERIZER_DISCARD, TRIANGLE_FAN, TRIANGLE_STRIP, TRIANGLES, Context,
                      Error, create_context)
from .jit import threads
from .shader_compiler import ShaderCompileError

__all__ = ["create_context", "threads", "Context", "Error", "ShaderCompileError", "NOTHING", "BLEND", "DEPTH_TEST",
           "CULL_FACE", "RASTERIZER_DISCARD", "PROGRAM_POINT_SIZE", "POINTS", "LINES", "LINE_LOOP", "LINE_STRIP",
           "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN"]

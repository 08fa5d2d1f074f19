"""moderngl's constants, the only copy: primitive modes and the enable flags (values as moderngl 5.13's,
so a scene may pass moderngl.TRIANGLES or pipeline.TRIANGLES). Also reachable on a context, as ctx.TRIANGLES."""

# ctx.enable() flags (moderngl's bit values, not GL enums)
NOTHING, BLEND, DEPTH_TEST, CULL_FACE, RASTERIZER_DISCARD, PROGRAM_POINT_SIZE = 0, 1, 2, 4, 8, 16

# primitive modes (GL enums)
POINTS, LINES, LINE_LOOP, LINE_STRIP, TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 0, 1, 2, 3, 4, 5, 6

FLAGS = ("NOTHING", "BLEND", "DEPTH_TEST", "CULL_FACE", "RASTERIZER_DISCARD", "PROGRAM_POINT_SIZE")
MODES = ("POINTS", "LINES", "LINE_LOOP", "LINE_STRIP", "TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN")

"""Triangles reaching far beyond the viewport, through the clipper.

Positions are given straight in clip space (a pass-through vertex shader), at
1e3 to 1e5 NDC units, in a 96x80 framebuffer. llvmpipe has no guard band for
our framebuffers: each of these is clipped against x = +-w and y = +-w, and
the clipped polygon is fanned.

The colour of every vertex is a *linear function of its NDC position*, one
function per triangle (e.g. c = (0.5 + 0.5 x, 0.5 + 0.5 y, 0.5 - 0.25 (x + y))),
so on screen it is a smooth gradient in [0, 1] even though the vertex values
are ~1e4 or 1e5: the clipper's interpolation (t <= 0.5 from the vertex nearer
the plane, float32) decides the bytes.

1. a background triangle whose vertices are ~1e5 away (covers everything);
2. wedges: one vertex inside, two far away on nearly the same ray;
3. a triangle with every vertex far outside whose thin middle crosses the view;
4. the same kind with w = 3.5 and w = 0.25 (clip space not NDC);
5. a triangle entirely outside on one side (culled by the outcodes).
"""
import moderngl
import numpy as np

from pipeline.tools.scene import library_program

from _scene_helpers import framebuffer

SIZE = (96, 80)
BACKGROUND = (0, 0, 0, 0)


# per-triangle colour functions: colour = A @ (x, y) + b of the NDC position
GRADIENTS = [
    (np.array([[0.5, 0.0], [0.0, 0.5], [-0.25, -0.25]]), np.array([0.5, 0.5, 0.5])),
    (np.array([[-0.4, 0.1], [0.2, 0.3], [0.0, -0.45]]), np.array([0.55, 0.4, 0.5])),
    (np.array([[0.0, -0.5], [0.45, 0.0], [0.3, 0.2]]), np.array([0.5, 0.5, 0.45])),
]


def vertex(x, y, w=1.0, z=0.0, gradient=0):
    """Clip-space (x, y, z, w) given in NDC units (times w), and the colour of its NDC position."""
    a, b = GRADIENTS[gradient]
    return (x * w, y * w, z * w, w, *(a @ (x, y) + b))


def render(ctx):
    tris = []
    # 1. background: ~1e5 NDC units out
    tris += [vertex(-1.0e5, -0.7e5), vertex(1.2e5, -0.9e5), vertex(0.3e4, 1.1e5)]
    # 2. wedges from an inside vertex to two far ones on nearly the same ray
    for k, (ax, ay) in enumerate(((1.0, 0.02), (0.3, 1.0), (-1.0, 0.5), (-0.2, -1.0))):
        d = np.array([ax, ay]) / np.hypot(ax, ay)
        n = np.array([-d[1], d[0]])
        far = 2.0e3 * 10 ** (k % 3)
        p0 = 0.1 * k * d - 0.05 * n
        p1 = far * d + 0.06 * far * n  # an opening angle of ~0.16 rad
        p2 = far * d - 0.10 * far * n
        tris += [vertex(*p0, gradient=1), vertex(*p1, gradient=1), vertex(*p2, gradient=1)]
    # 3. every vertex far outside, a thin band (0.3 NDC units at x = 0) through the middle of the view
    tris += [vertex(-3.0e4, -299.9, gradient=2), vertex(3.0e4, 300.1, gradient=2), vertex(3.0e4, 300.7, gradient=2)]
    tris += [vertex(-5.0e3, -0.4, gradient=2), vertex(5.0e3, -0.9, gradient=2), vertex(4.0e3, -0.6, gradient=2)]
    # 4. clip space with w != 1
    tris += [vertex(-2.0e3, -0.8, w=3.5, gradient=1), vertex(0.7, 2.5e3, w=3.5, gradient=1),
             vertex(-1.5e3, 1.3e3, w=3.5, gradient=1)]
    tris += [vertex(0.6, -9.0e4, w=0.25, gradient=2), vertex(0.9, 9.0e4, w=0.25, gradient=2),
             vertex(8.0e4, -0.5, w=0.25, gradient=2)]
    # 5. all on the far right: culled by the x <= w outcode, draws nothing
    tris += [vertex(1.5e3, -1e4), vertex(1e5, 0.0), vertex(2.0, 1e4)]

    fbo = framebuffer(ctx, SIZE)
    prog = library_program(ctx, "clip_space")
    vbo = ctx.buffer(np.array(tris, dtype="f4").tobytes())
    ctx.vertex_array(prog, [(vbo, "4f 3f", "in_pos", "in_color")]).render(moderngl.TRIANGLES)
    return fbo

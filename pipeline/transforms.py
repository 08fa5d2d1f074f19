"""4x4 matrices for scenes, in float64 as NumPy computes them (the same matrix then goes to both pipelines):
rows are rows, so write them to a mat4 uniform with `column_major(m)`, as moderngl expects."""
import numpy as np


def perspective(fovy_degrees, aspect, near, far):
    """gluPerspective: right-handed eye space, clip z from -w (near) to w (far)."""
    f = 1.0 / np.tan(np.radians(fovy_degrees) / 2.0)
    return np.array([[f / aspect, 0, 0, 0],
                     [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                     [0, 0, -1, 0]])


def look_at(eye, target, up=(0.0, 1.0, 0.0)):
    """gluLookAt: the view matrix of a camera at `eye` looking at `target`."""
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def translate(x, y, z):
    m = np.identity(4)
    m[:3, 3] = (x, y, z)
    return m


def scale(s):
    return np.diag([s, s, s, 1.0])


def column_major(m):
    """The bytes of a 4x4 (or 3x3) matrix as a GLSL mat4 (mat3) uniform takes them."""
    return np.asarray(m, "f4").T.tobytes()

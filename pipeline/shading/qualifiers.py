"""The parts of the shader dialect that are not value types: interpolation qualifiers for varyings and
`discard()`. Re-exported by pipeline.glsl, so a shader module needs only `from pipeline.glsl import *`."""

# A varying component's interpolation, as the clipper and the fragment loop receive it (one int8 each).
SMOOTH, FLAT, NOPERSPECTIVE = 0, 1, 2
INTERPOLATION_CODES = {"smooth": SMOOTH, "flat": FLAT, "noperspective": NOPERSPECTIVE}


class Qualified:
    """A varying's type with its interpolation qualifier, e.g. `flat(vec3)` in a return annotation."""
    __slots__ = ("type", "interpolation")

    def __init__(self, type_, interpolation):
        self.type = type_
        self.interpolation = interpolation

    def __repr__(self):
        return f"{self.interpolation}({getattr(self.type, 'glsl_name', self.type)})"


def smooth(type_):
    """Perspective-correct interpolation (GLSL's default)."""
    return Qualified(type_, "smooth")


def flat(type_):
    """The provoking vertex's value, not interpolated: the last vertex's, or the first's under
    ctx.provoking_vertex = FIRST_VERTEX_CONVENTION."""
    return Qualified(type_, "flat")


def noperspective(type_):
    """Linear interpolation in window space."""
    return Qualified(type_, "noperspective")


class Discard(Exception):
    """Raised by discard() when a fragment shader runs as plain Python (debug mode)."""


def discard():
    """End the fragment shader and write nothing. Compiled shaders never call this: the shader compiler
    rewrites the statement `discard()` into a return that marks the fragment dead."""
    raise Discard()

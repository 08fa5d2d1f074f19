"""dFdx, dFdy and fwidth (GLSL 3.30 section 8.8). A fragment shader that calls them runs over 2x2 quads in
lockstep (compiler/quads.py), which computes them from the quad's four lanes as llvmpipe does
(lp_bld_quad.c): dFdx(p) = p(x + 1, y) - p(x, y) and dFdy(p) = p(x, y + 1) - p(x, y), both from the quad's
even row or column, and fwidth(p) = abs(dFdx(p)) + abs(dFdy(p)). The functions here are their names; called
anywhere else (a vertex shader, a helper) the compiler refuses them."""


def _not_in_a_quad(name):
    def derivative(p):
        raise RuntimeError(f"{name}() is computed over the fragment stage's 2x2 quads: call it in a fragment "
                           "shader itself")
    derivative.__name__ = derivative.__qualname__ = name
    return derivative


dFdx = _not_in_a_quad("dFdx")
dFdx.__doc__ = "The derivative of p along window x: p(x + 1, y) - p(x, y) within the 2x2 quad."
dFdy = _not_in_a_quad("dFdy")
dFdy.__doc__ = "The derivative of p along window y (up): p(x, y + 1) - p(x, y) within the 2x2 quad."
fwidth = _not_in_a_quad("fwidth")
fwidth.__doc__ = "abs(dFdx(p)) + abs(dFdy(p))."

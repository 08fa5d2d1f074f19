"""From Python shader functions to compiled stage loops: the shader interface read from signatures
(interface), the source rewritten for Numba (transform), the two shaders linked (link), error messages cut
down to the user's file and line (errors), and the generated per-program module with its cache (kernel_module)."""

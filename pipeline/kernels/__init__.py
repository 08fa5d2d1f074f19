"""The compiled stage loops: how they are compiled (jit), their argument lists declared once (interface),
and the templates of the per-program vertex loop (vertex_loop) and raster-and-fragment loop (fragment_loop)."""

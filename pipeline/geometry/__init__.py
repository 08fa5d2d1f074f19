"""From a draw's vertices to window-space triangles: vertex fetch (buffer formats), primitive assembly,
clipping, the viewport transform and face culling (llvmpipe's draw module)."""

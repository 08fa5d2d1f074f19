"""Per-fragment operations after the shader: the depth test, the output merge, and the pixel formats they
read and write."""

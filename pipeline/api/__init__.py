"""The moderngl surface, one object per module as moderngl's own package: context, buffer, program (with its
uniforms and attributes), vertex_array, renderbuffer, framebuffer; constants holds the modes and flags."""

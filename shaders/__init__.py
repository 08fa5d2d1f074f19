"""The shader library: each module defines `vertex` and `fragment` in the Python shader dialect
(pipeline.glsl); glsl_reference/ holds the GLSL 330 twin of each, drawn by OpenGL in the cross-check."""

"""Rasterization: fixed-point triangle setup and coverage (rasterizer), plane equations and attribute
interpolation (interpolation), as llvmpipe's lp_setup and lp_rast do them."""

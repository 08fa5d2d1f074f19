"""The test suite. unit/ mirrors the package (a folder per subpackage, a file per module), conformance/
draws whole scenes on the emulator and on llvmpipe, tools/ covers pipeline.tools and the benchmarks;
scenes/ holds the scene files and shaders_for_tests/ shaders made for tests. Tests that need the reference
OpenGL (moderngl on headless EGL, Mesa llvmpipe) are marked `gl`; without it they fail, never skip."""

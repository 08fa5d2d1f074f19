"""Test order. The reference renderer is one moderngl context per process, shared by every test; reference.
reset_state puts its GL state back, but llvmpipe keeps one thing GL state does not show: after a draw into a
half-float ('f2') attachment whose fragments fail the depth test, the rasterizer thread that ran it keeps
denormals unflushed (MXCSR's DAZ/FTZ, which llvmpipe turns off around the half-float store, not turned back on)
for the rest of the process, so later draws on that thread keep denormals that llvmpipe otherwise flushes
(found by `python -m pipeline fuzz-states`; measured: 8 rows of tests/scenes/texture_lookups.py, the denormals
scene). Not emulated: which tiles that thread draws is up to llvmpipe's scheduling. Tests marked
`changes_llvmpipe_history` therefore run after all the others."""


def pytest_collection_modifyitems(items):
    items.sort(key=lambda item: item.get_closest_marker("changes_llvmpipe_history") is not None)

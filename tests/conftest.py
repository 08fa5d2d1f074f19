"""Test order. The reference renderer is one moderngl context per process, shared by every test; reference.
reset_state puts its GL state back, but llvmpipe keeps history GL state does not show: after a depth-tested
draw into a framebuffer of several attachments, the same later one-attachment scene comes out different in
llvmpipe (measured: NEAREST lookups of tests/scenes/texture_lookups.py differ in 8 rows; not emulated). Tests
marked `changes_llvmpipe_history` therefore run after all the others."""


def pytest_collection_modifyitems(items):
    items.sort(key=lambda item: item.get_closest_marker("changes_llvmpipe_history") is not None)

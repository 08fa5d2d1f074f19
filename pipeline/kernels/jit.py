"""The one way this package compiles its loops: nopython, float32-exact (no fastmath), GLSL division
semantics (x / 0 is inf or NaN, never an exception), cached on disk, GIL released."""
import numba
from numba import njit


def kernel(function):
    """A stage loop or helper: compiled once and cached in __pycache__ beside its module."""
    return njit(cache=True, nogil=True, error_model="numpy")(function)


def parallel_kernel(function):
    """A stage loop whose prange loop runs on all threads (Numba's threading layer; omp or tbb)."""
    return njit(cache=True, nogil=True, error_model="numpy", parallel=True)(function)


def threads():
    """How many threads the emulator's parallel stage loops use."""
    return numba.get_num_threads()

"""The one way this package compiles its loops: nopython, float32-exact (no fastmath), GLSL division
semantics (x / 0 is inf or NaN, never an exception), cached on disk, GIL released; and function names that
no other process gives to another function."""
import itertools
import secrets

import numba
from numba import njit
from numba.core.bytecode import FunctionIdentity


def _process_unique_function_names():
    """Numba names each function it compiles after its qualified name and a number from a per-process
    counter (FunctionIdentity._unique_ids, from 1), and a kernel loaded from the on-disk cache keeps the
    names of the process that compiled it. A function compiled here can then have the name of a different
    function inside a cached kernel, and the JIT links the kernel's call to this one: wrong pictures
    (measured: `fuzz-shaders` seed 100, refused programs then cached ones, 20 of 309 different; issue 13).
    Each process counts from its own random 62-bit start, so names of different processes never meet."""
    FunctionIdentity._unique_ids = itertools.count(secrets.randbits(62) + 1)


_process_unique_function_names()


def kernel(function):
    """A stage loop or helper: compiled once and cached in __pycache__ beside its module."""
    return njit(cache=True, nogil=True, error_model="numpy")(function)


def parallel_kernel(function):
    """A stage loop whose prange loop runs on all threads (Numba's threading layer; omp or tbb)."""
    return njit(cache=True, nogil=True, error_model="numpy", parallel=True)(function)


def threads():
    """How many threads the emulator's parallel stage loops use."""
    return numba.get_num_threads()

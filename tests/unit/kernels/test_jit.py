"""Function names no two processes share (kernels/jit.py): a kernel loaded from the cache keeps the names
of the process that compiled it, so a process that numbered its own functions from 1 again linked cached
kernels to the wrong functions (fuzz-shaders seed 100: after refused programs, 20 of 309 cached programs
drew different pictures; issue 13)."""
import subprocess
import sys

from tests.helpers import REPO

FIRST_ID = ("import pipeline.glsl\nfrom numba.core.bytecode import FunctionIdentity\n"
            "print(next(FunctionIdentity._unique_ids))")


def test_each_process_numbers_its_functions_from_its_own_random_start():
    starts = [int(subprocess.run([sys.executable, "-c", FIRST_ID], cwd=REPO, capture_output=True, text=True,
                                 check=True, timeout=120).stdout) for _ in range(2)]
    assert starts[0] != starts[1] and min(starts) > 1 << 32

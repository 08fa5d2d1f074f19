"""The depth test against the Z24 depth buffer (fragment z converted by pixel_formats.to_z24), as
llvmpipe compares (lp_bld_depth.c): unsigned integer compares."""
from ..kernels.jit import kernel

NEVER, LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL, ALWAYS = range(8)
FUNCTIONS = {"0": NEVER, "<": LESS, "==": EQUAL, "<=": LEQUAL, ">": GREATER, "!=": NOTEQUAL, ">=": GEQUAL,
             "1": ALWAYS}


@kernel
def passes(function, fragment_z, stored_z):
    """The depth test without branches, so that loops over spans vectorize: the functions' codes are GL's
    bit patterns (less = 1, equal = 2, greater = 4, and their unions)."""
    return ((((function & 1) != 0) & (fragment_z < stored_z)) | (((function & 2) != 0) & (fragment_z == stored_z))
            | (((function & 4) != 0) & (fragment_z > stored_z)))

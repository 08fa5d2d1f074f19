"""The API's exception (moderngl.Error's counterpart) and its input conversion."""
import numpy as np


class Error(Exception):
    """Raised for invalid use of the API; the message names the object, the argument and the problem."""


def as_bytes(data):
    """Bytes from bytes-like data or a NumPy array (C order), as moderngl accepts them."""
    if isinstance(data, np.ndarray):
        return np.ascontiguousarray(data).tobytes()
    return bytes(data)

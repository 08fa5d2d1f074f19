"""Vertex formats: parsing a format string, decoding attributes, against values worked out by hand."""
import numpy as np
import pytest

from pipeline.geometry.vertex_fetch import FormatError, decode_field, parse_format

f32 = np.float32


def test_parse_format_offsets_and_divisors():
    fmt = parse_format("3f 4f1 2x 2i /i")
    assert [(f.kind, f.size, f.count, f.offset) for f in fmt.fields] == [("f", 4, 3, 0), ("f", 1, 4, 12),
                                                                         ("i", 4, 2, 18)]
    assert fmt.stride == 26 and fmt.divisor == 1
    assert parse_format("2f8 /v").stride == 16


@pytest.mark.parametrize("text", ["3q", "", "5f", "3f /x", "3f2f", "0f"])
def test_parse_format_rejects(text):
    with pytest.raises(FormatError):
        parse_format(text)


def test_decode_normalized_bytes_and_defaults():
    fmt = parse_format("2f1 2x")
    data = bytes([0, 255, 9, 9, 51, 102, 9, 9])
    out = decode_field(data, fmt, fmt.fields[0], 2, 4, integer=False)
    # missing z, w take (0, 1); unsigned normalized bytes are c / 255
    assert out.tolist() == [[0.0, 1.0, 0.0, 1.0], [f32(51) / f32(255), f32(102) / f32(255), 0.0, 1.0]]

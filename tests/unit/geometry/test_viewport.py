"""The viewport transform, against values worked out by hand."""
import numpy as np

from pipeline.geometry import viewport

f32 = np.float32


def test_viewport_transform_both_roundings():
    scale, translate = viewport.viewport_transform_constants((10, 20, 101, 51))
    assert scale.tolist() == [50.5, 25.5, 0.5] and translate.tolist() == [60.5, 45.5, 0.5]
    positions = np.array([[0.3, -0.7, 0.1, 0.9]] * 2, np.float32)
    window = viewport.to_window(positions, np.array([False, True]), scale, translate)
    oow = f32(1) / f32(0.9)
    x_ndc = f32(f32(0.3) * oow)
    fused = f32(np.float64(x_ndc) * np.float64(scale[0]) + np.float64(translate[0]))
    assert window[0, 0] == fused                                  # the JIT's fma
    assert window[1, 0] == f32(f32(x_ndc * scale[0]) + translate[0])  # the C path
    assert window[0, 3] == oow

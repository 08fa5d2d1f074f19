"""Every scene in tests/scenes/ (files not starting with '_', which are the scenes' shared helpers and the
CLI tests' scene), drawn on the emulator and on Mesa llvmpipe (moderngl, headless EGL), must agree byte for
byte: no coverage mismatch, no differing byte.

There is no skip: without EGL/Mesa, render_both raises pipeline.tools.reference.ReferenceUnavailable and the
test fails, saying what to install.
"""
import pytest

from pipeline.tools.compare import compare_images
from pipeline.tools.scene import background_of, load_scene, render_both
from tests.helpers import SCENES as SCENES_DIR

SCENES = sorted(p for p in SCENES_DIR.glob("*.py") if not p.name.startswith("_"))

# Scenes allowed to differ, with the tightest bound measured and why (documented llvmpipe behaviour the
# emulator cannot reproduce yet). Empty: every scene is byte-exact.
#   name: {"max_diff": int, "max_differing_pixels": int}
TOLERATED = {}


def _summary(report):
    at = report["max_diff_at"]
    where = "" if at is None else (f"; largest difference {report['max_diff']} at (x={at['x']}, y={at['y']}): "
                                   f"emulator {tuple(at['emulator'])}, opengl {tuple(at['reference'])}")
    return (f"{report['pixels'] - report['equal_pixels']} of {report['pixels']} pixels differ, "
            f"{report['pixels'] - report['within_1_pixels']} by more than 1 LSB; coverage mismatches "
            f"{report['coverage_mismatches']} (emulator only {report['emulator_only']}, "
            f"opengl only {report['reference_only']}){where}")


def test_scenes_found():
    assert len(SCENES) >= 13, [p.name for p in SCENES]


@pytest.mark.gl
@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_scene_matches_llvmpipe(path):
    module = load_scene(path)
    emulator, reference = render_both(module)
    report = compare_images(emulator, reference, background_of(module))
    assert report["coverage_mismatches"] == 0, _summary(report)
    bound = TOLERATED.get(path.stem)
    if bound is None:
        assert report["identical"], _summary(report)
    else:
        assert report["max_diff"] <= bound["max_diff"], _summary(report)
        assert report["pixels"] - report["equal_pixels"] <= bound["max_differing_pixels"], _summary(report)

"""The fixed-function state fuzzer (`python -m pipeline fuzz-states`): its cases are their (seed, index), cover
every format and kind of state and survive JSON; NaNs compare equal; the shrinker keeps a difference; a seeded
subset of its campaign agrees byte for byte with llvmpipe and a written scene draws as its case.

Seed 1's campaign of 300 cases (48 layouts) differed in one case, seed 2's (300) in two, from two causes since
fixed (their scenes are identical now): a scissored depth clear, which Mesa draws as a quad
(pixel_formats.quad_clear_z24), and RGBA32F blending with separate equations, where MIN or MAX make their part's
factors ONE for the other part's shortcuts too (float_blending.py). Four more differed from the campaign's
llvmpipe only (its leaked denormal state, see tests/conftest.py), not from a fresh process's."""
from dataclasses import replace

import numpy as np
import pytest

from pipeline.tools import state_fuzz
from pipeline.tools.scene import load_scene, render_both
from pipeline.tools.state_fuzz import (DTYPES, Case, Outcome, buffer_image, differing, features, random_case, shrink,
                                       write_scene)

# the test's cases: seed 1's layouts from a pool of 3 (3 fragment loops to compile), small framebuffers
SEED, LAYOUTS, CASES = 1, 3, 20


def test_a_case_is_its_seed_and_index_and_survives_json():
    case = random_case(3, 41)
    assert case.to_json() == random_case(3, 41).to_json() != random_case(3, 42).to_json()
    for index in range(40):
        case = random_case(2, index, layouts=0)
        assert Case.from_json(case.to_json()).to_json() == case.to_json()


def test_cases_cover_every_format_and_kind_of_state():
    cases = [random_case(5, index, layouts=0) for index in range(300)]
    attachments = [a for case in cases for a in case.attachments]
    assert {a.dtype for a in attachments} == set(DTYPES)
    assert {a.components for a in attachments} == {a.output for a in attachments} == {1, 2, 3, 4}
    assert {a.texture for a in attachments} == {True, False}
    assert {len(case.attachments) for case in cases} == {1, 2, 3, 4}
    assert {case.depth for case in cases} == {True, False}
    draws = [draw for case in cases for draw in case.draws]
    assert {len(d.blend) for d in draws if d.blend} == {2, 4}
    assert {len(d.blend_equation) for d in draws if d.blend} == {1, 2}
    assert {f for d in draws if d.blend for f in d.blend} >= set(state_fuzz.FACTORS)
    assert {e for d in draws if d.blend for e in d.blend_equation} == set(state_fuzz.EQUATIONS)
    assert {d.mode for d in draws} == set(state_fuzz.MODES)
    assert {case.samples for case in cases} == {0, 1, 2, 4}
    assert all(a.kind == "f" for case in cases if case.samples for a in case.attachments)
    assert {d.multisample for case in cases if case.samples for d in case.draws} == {True, False}
    assert not any(d.multisample and (d.mode in state_fuzz.POINTS_AND_LINES or d.wireframe)
                   for case in cases if case.samples for d in case.draws)   # refused: llvmpipe's own rules
    assert {d.point_size for d in draws} == set(state_fuzz.POINT_SIZES)
    assert {d.line_width for d in draws} == set(state_fuzz.LINE_WIDTHS)
    assert {d.provoking_vertex for d in draws} == {"first", "last"}
    assert {d.cull_face for d in draws} == {None, *state_fuzz.CULL_FACES}
    used = set().union(*(features(case) for case in cases))
    assert used >= {"blend", "blend_equation", "depth_test", "depth_func", "depth_mask", "cull_face", "front_face",
                    "color_mask", "scissor", "polygon_offset", "provoking_vertex", "depth_clamp_range", "viewport",
                    "clear", "clear(viewport=)", "scale", "use_flat", "ioffset", "indexed", "point_size",
                    "line_width", "wireframe", "multisample", "samples=4"}
    colours = np.concatenate([np.asarray(d.vertices)[:, 4:8] for d in draws])
    assert np.isnan(colours).any() and np.isinf(colours).any() and (colours < 0).any() and (colours > 1e30).any()


def test_any_nan_equals_any_nan_and_nothing_else_is_forgiven():
    ours = np.array([[[np.nan, 0.0, 1.0]]], np.float32)
    theirs = ours.copy()
    theirs.view(np.uint32)[0, 0, 0] = 0xFFC00001            # another NaN
    assert not differing(ours, theirs).any()
    theirs[0, 0, 1] = -0.0                                  # the sign of zero counts
    assert differing(ours, theirs).all()
    halves = np.array([[[np.nan]]], np.float16)
    assert not differing(halves, np.array([[[-np.nan]]], np.float16)).any()
    assert differing(np.array([[[3]]], np.uint8), np.array([[[4]]], np.uint8)).all()


class PlantedDifference:
    """'Differs' in the depth buffer exactly when a draw has the marked vertex colour, whatever else it has."""

    MARK = 0.123

    def check(self, case):
        marked = any(abs(v[4] - self.MARK) < 1e-9 for d in case.draws for v in d.vertices)
        return Outcome("differ", labels=("depth",)) if marked and case.depth else Outcome("identical")


def test_shrink_finds_the_one_triangle_and_drops_the_rest():
    case = random_case(5, 7, layouts=0)
    while len(case.draws) < 3:
        case.draws += random_case(5, len(case.draws) + 20, layouts=0).draws
    case.depth = True
    target = case.draws[1]
    target.mode, target.indices = "triangles", None
    target.vertices = target.vertices[:len(target.vertices) // 3 * 3] + [[0, 0, 0, 1, PlantedDifference.MARK] +
                                                                         [0] * 11] * 3
    minimal = shrink(case, PlantedDifference(), "depth")
    assert len(minimal.draws) == 1 and len(minimal.draws[0].vertices) == 3
    assert features(minimal) == [] and len(minimal.attachments) == 1 and not minimal.attachments[0].texture


def test_a_scene_image_is_the_buffers_bytes():
    floats = np.array([[[1.0, np.nan]], [[-2.0, 0.5]]], np.float32)   # 2x1 pixels of 8 bytes
    image = buffer_image(floats)
    assert image.shape == (2, 2, 4) and image.dtype == np.uint8
    assert image[1].tobytes() == floats[1].tobytes()
    bytes3 = np.arange(6, dtype=np.uint8).reshape(1, 2, 3)
    assert buffer_image(bytes3).tolist() == [[[0, 1, 2, 255], [3, 4, 5, 255]]]


@pytest.fixture(scope="module")
def renderers(tmp_path_factory):
    return state_fuzz.Renderers(tmp_path_factory.mktemp("state_fuzz"))


def _small(case):
    return replace(case, size=(min(case.size[0], 16), min(case.size[1], 16)))


@pytest.mark.gl
def test_seeded_cases_agree_byte_for_byte(renderers):
    outcomes, covered = {}, 0
    for index in range(CASES):
        case = _small(random_case(SEED, index, LAYOUTS))
        outcome = renderers.check(case, fresh=True)       # llvmpipe's leaked denormal state: see state_fuzz.py
        outcomes[index] = (outcome.status, outcome.where or outcome.message)
        if outcome.status == "identical":
            drawn, _ = renderers.draw(case)
            blank, _ = renderers.draw(replace(case, draws=[replace(d, vertices=[[0.0] * 16] * 3, indices=None)
                                                           for d in case.draws]))
            covered += any(differing(a, b).any() for a, b in zip(drawn, blank))
    assert {index: o for index, o in outcomes.items() if o[0] != "identical"} == {}
    assert covered > CASES // 2         # the draws reach the buffers, not just the clears


@pytest.mark.gl
def test_a_written_scene_draws_like_its_case(renderers, tmp_path):
    case = _small(random_case(SEED, 3, LAYOUTS))
    path = tmp_path / "state_case.py"
    write_scene(case, Outcome("differ", labels=(state_fuzz.buffer_labels(case)[-1],), where="planted"), SEED, 3, path)
    scene = load_scene(path)
    assert Case.from_json(scene.CASE.to_json()).to_json() == case.to_json()
    emulated, expected = render_both(scene)
    assert np.array_equal(emulated, buffer_image(renderers.draw(case)[0][scene.SHOW]))
    assert np.array_equal(emulated, expected)

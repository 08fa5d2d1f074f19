"""The texture fuzzer (`python -m pipeline fuzz-textures`): its random cases cover every dtype, filter and
kind of state, are the same for a (seed, index), and survive the trip through a reproducer scene; a seeded
subset of its campaign is clean, bit for bit on llvmpipe and in debug mode."""
import numpy as np
import pytest

from pipeline.tools.scene import load_scene
from pipeline.tools.texture_fuzz import (DTYPES, FILTER_NAMES, IMAGE_FILTERS, Case, random_case, reproducer_source,
                                         run_campaign)

FILTER_PAIRS = {(minify, magnify) for minify in FILTER_NAMES for magnify in IMAGE_FILTERS}
# Seed 1's cases 0-47, and six more that complete the filter pairs. Its campaign of 5,000 cases still differs
# in 37, from one cause: a mip-LINEAR lookup whose lod has no fraction (clamped below 0 or past the last level)
# is not lerped by the emulator, while llvmpipe lerps all 8 pixels of a 4x2 group when one of them needs it,
# which turns a -0.0 or denormal texel into +0.0 (reported to the sampling's owners).
SEEDED_CASES = list(range(48)) + [62, 78, 89, 105, 140, 201]


def _state_filter(case):
    """The filter pair a case's lookups go through (none for a unit without a texture or sampler)."""
    if case.sampler is not None:
        return tuple(case.sampler["filter"])
    return None if case.no_texture else tuple(case.filter)


def test_cases_cover_every_dtype_filter_and_kind_of_state():
    cases = [random_case(5, index) for index in range(400)]
    assert {case.dtype for case in cases} == set(DTYPES)
    assert {_state_filter(case) for case in cases} - {None} == FILTER_PAIRS
    assert {case.components for case in cases} == {1, 2, 3, 4}
    assert any(case.no_texture for case in cases)
    assert any(case.sampler is not None and case.sampler["border"] is not None for case in cases)
    assert any(case.sampler is not None and case.sampler["lods"] is not None for case in cases)
    assert any(case.mipmaps is not None and case.mipmaps != (0, 1000) for case in cases)
    assert any(len(case.levels) > 1 for case in cases)
    assert all(case.mipmaps is None for case in cases if case.dtype[0] != "f")   # glGenerateMipmap refuses them
    sides = {side for case in cases for side in case.size}
    assert {1, 64, 70} <= sides and min(sides) == 1 and max(sides) == 70


def test_a_case_is_its_seed_and_index_and_survives_a_reproducer(tmp_path):
    case = random_case(3, 41)
    assert case.to_json() == random_case(3, 41).to_json() != random_case(3, 42).to_json()
    assert Case.from_json(case.to_json()).to_json() == case.to_json()
    path = tmp_path / "reproducer.py"
    path.write_text(reproducer_source(case, slot=5, bands=[0, 2]))
    scene = load_scene(path)
    assert scene.SLOT == 5 and scene.CASE.bands == (0, 2)
    assert np.array_equal(scene.CASE.coordinates, case.coordinates, equal_nan=True)
    assert scene.CASE.levels == case.levels and scene.CASE.sampler == case.sampler


@pytest.mark.gl
def test_seeded_cases_agree_bit_for_bit(tmp_path):
    cases = [random_case(1, index) for index in SEEDED_CASES]
    assert {case.dtype for case in cases} == set(DTYPES)
    assert {_state_filter(case) for case in cases} - {None} == FILTER_PAIRS
    result = run_campaign(SEEDED_CASES, seed=1, per_program=16, folder=tmp_path, debug_every=6, progress=False)
    assert [d.example for d in result.differences] == []
    assert result.cases == len(SEEDED_CASES) and min(result.lookups.values()) > 0

"""The texture fuzzer (`python -m pipeline fuzz-textures`): its random cases cover every dtype, filter and
kind of state, and the other targets' lookups, are the same for a (seed, index), a 2D case whatever the
targets, and survive the trip through a reproducer scene; a seeded subset of its campaign is clean, bit for
bit on llvmpipe and in debug mode, for every target."""
from collections import Counter

import numpy as np
import pytest

from pipeline.tools.scene import load_scene
from pipeline.tools.texture_fuzz import (COMPARE_FUNCS, DTYPES, FILTER_NAMES, IMAGE_FILTERS, LINEAR, LOOKUPS, TARGETS,
                                         Case, random_case, reproducer_source, run_campaign)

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


# seed 1's first cases of each other target in a campaign of every target (case i of seed 1 is 2D for the
# others: 5, 11, ...)
TARGET_CASES = [3, 8, 10, 14, 1, 12, 13, 16, 2, 4, 9, 15, 6, 19, 25, 33, 0, 17, 18, 26]


def test_a_2d_case_is_the_same_whatever_the_targets():
    for index in range(60):
        case = random_case(1, index, TARGETS)
        assert case.target != "2D" or case.to_json() == random_case(1, index).to_json()
    assert {random_case(1, index, TARGETS).target for index in range(60)} == set(TARGETS)


def test_the_other_targets_cover_their_lookups_offsets_and_states(tmp_path):
    cases = [case for case in (random_case(2, index, TARGETS) for index in range(900)) if case.target != "2D"]
    for reads, lookups in LOOKUPS.items():
        drawn = Counter(case.lookups[band] for case in cases if case.reads == reads for band in case.bands)
        assert {name for name, _ in drawn} == {name for name, _, _ in lookups}, reads
        assert {offset for name, offset in drawn if "Offset" in name} <= {0, 1, 2, 3}
        assert {offset for name, offset in drawn if "Offset" in name} == ({0, 1, 2, 3} if reads != "cube" else set())
    cubes = [case for case in cases if case.target == "cube"]
    assert {case.size[0] for case in cubes} >= {1, 2, 32, 33} and {case.dtype for case in cubes} == {"f1", "f2", "f4"}
    assert {case.size[2] for case in cases if case.target == "array"} == {1, 2, 3, 4, 5, 6}
    assert 1 in {case.size[2] for case in cases if case.target == "3D"}
    assert {case.compare for case in cases if case.target == "shadow"} == set(COMPARE_FUNCS)
    for case in cubes:       # llvmpipe's seamless LINEAR reads outside the face for a NaN t
        if LINEAR in case.filter:
            assert not np.isnan(case.coordinates[:, :8, 1]).any()
    case = cubes[0]
    path = tmp_path / "reproducer.py"
    path.write_text(reproducer_source(case, slot=2, bands=[1, 3]))
    scene = load_scene(path)
    assert scene.CASE.lookups == case.lookups and scene.CASE.bands == (1, 3)
    assert np.array_equal(scene.CASE.coordinates, case.coordinates, equal_nan=True)


@pytest.mark.gl
def test_seeded_cases_of_the_other_targets_agree_bit_for_bit(tmp_path):
    cases = [random_case(1, index, TARGETS) for index in TARGET_CASES]
    assert Counter(case.target for case in cases) == dict.fromkeys(TARGETS[1:], 4)
    result = run_campaign(TARGET_CASES, seed=1, per_program=10, folder=tmp_path, debug_every=4, progress=False,
                          targets=TARGETS)
    assert [d.example for d in result.differences] == []
    assert result.cases == len(TARGET_CASES) and set(result.cases_by_target) == set(TARGETS[1:])
    assert sum(result.debugged.values()) > 0

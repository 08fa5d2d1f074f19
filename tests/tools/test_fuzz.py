"""The differential fuzzer: a seeded few hundred random scenes agree byte for byte (colour and depth) with
llvmpipe on every run; the shrinker and the scene writer work (checked on a planted difference); a campaign
split over worker processes or a Dask cluster draws the same cases with the same verdicts."""
import numpy as np
import pytest

from pipeline.tools import fuzz
from pipeline.tools.scene import load_scene, render_both


@pytest.fixture(scope="module")
def renderers():
    return fuzz.Renderers()


@pytest.mark.gl
@pytest.mark.parametrize("seed", [11, 12, 13])
def test_random_scenes_are_identical(renderers, seed):
    found = {}
    for index in range(100):
        case = fuzz.random_case(np.random.default_rng([seed, index]))
        kind = fuzz.classify(*renderers.draw(case))
        if kind:
            found[index] = (kind, fuzz.describe_difference(*renderers.draw(case)))
    assert not found


@pytest.mark.gl
def test_cases_cover_pixels_and_write_depth(renderers):
    covered = depth_written = 0
    for index in range(50):
        (colour, depth), _ = renderers.draw(fuzz.random_case(np.random.default_rng([11, index])))
        covered += (colour[..., 3] > 0).any()
        depth_written += (depth < 1).any()
    assert covered > 25 and depth_written > 15  # the cases exercise the pipeline, not just clears


class PlantedDifference:
    """A renderer pair that 'differs' exactly when a draw contains the marked vertex."""

    MARK = 0.123

    def draw(self, case):
        differs = any(abs(v[4] - self.MARK) < 1e-6 for d in case.draws for v in d.vertices)
        size = case.size
        colour = np.zeros((size[1], size[0], 4), np.uint8)
        depth = np.ones((size[1], size[0]), np.float32)
        other = colour.copy()
        other[0, 0, 0] = 7 if differs else 0
        return (colour, depth), (other, depth)


def test_shrink_finds_the_one_triangle():
    case = fuzz.random_case(np.random.default_rng([5, 5]))
    while len(case.draws) < 3:
        case.draws += fuzz.random_case(np.random.default_rng([5, len(case.draws) + 9])).draws
    target = case.draws[1]
    target.mode, target.indices = "triangles", None
    target.vertices = target.vertices[:len(target.vertices) // 3 * 3] + [[0, 0, 0, 1, PlantedDifference.MARK, 0, 0]] * 3
    renderers = PlantedDifference()
    assert fuzz.classify(*renderers.draw(case)) == "colour"
    minimal = fuzz.shrink(case, renderers, "colour")
    assert len(minimal.draws) == 1 and len(minimal.draws[0].vertices) == 3


@pytest.mark.gl
def test_written_scene_draws_like_the_case(renderers, tmp_path):
    case = fuzz.random_case(np.random.default_rng([11, 3]))
    path = tmp_path / "fuzz_case.py"
    fuzz.write_scene(case, "colour", "planted", path)
    emulated, expected = render_both(load_scene(path))
    assert np.array_equal(emulated, renderers.draw(case)[0][0])
    assert np.array_equal(emulated, expected)


def _digest_drawn_here(seed, index):
    import hashlib
    import pipeline
    case = fuzz.random_case(np.random.default_rng([seed, index]))
    colour, depth = fuzz.read_buffers(fuzz.render_case(pipeline.create_context(), case), case.size)
    return hashlib.sha1(colour.tobytes() + depth.tobytes()).hexdigest()


@pytest.mark.gl
def test_a_campaign_split_over_processes_draws_the_same_cases_with_the_same_verdicts():
    here = fuzz.fuzz(45, 21, progress=False)[1]
    split = fuzz.fuzz(45, 21, progress=False, jobs=2)[1]
    assert split == here and [o.index for o in split] == list(range(45))   # three chunks, in case order
    assert all(o.kind is None for o in split)
    assert [split[i].digest for i in (0, 44)] == [_digest_drawn_here(21, i) for i in (0, 44)]


@pytest.mark.gl
def test_a_campaign_on_a_dask_cluster_draws_the_same_cases_with_the_same_verdicts():
    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_cluster = fuzz.fuzz(25, 22, progress=False, scheduler=cluster.scheduler_address)[1]
    assert on_cluster == fuzz.fuzz(25, 22, progress=False)[1]
    assert on_cluster[7].digest == _digest_drawn_here(22, 7)


def test_fuzz_refuses_no_jobs(capsys):
    from pipeline.__main__ import main
    assert main(["fuzz", "--cases", "1", "--jobs", "0"]) == 2
    assert "--jobs must be at least 1" in capsys.readouterr().err

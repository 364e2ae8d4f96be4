"""The completion pipeline end to end on tiny trained models: invariants, determinism, bad input, CLI."""

from pathlib import Path

import numpy as np
import pytest
import torch

from olsd_ros.cli.main import main
from olsd_ros.config import bf16_supported
from olsd_ros.data import semantickitti as sk
from olsd_ros.errors import DataFormatError, OlsdError
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.options import SamplingOptions
from olsd_ros.pipeline import CompletionPipeline
from olsd_ros.spec import KITTI
from olsd_ros.structure.condition import coarse_state_of_scan
from olsd_ros.taxonomy import IGNORE

KITTI_MODELS = Path(__file__).resolve().parents[1] / "models" / "kitti"
STAGES = {"voxelize", "carve", "structure", "graph", "latent", "decode", "observe", "total", "refine"}


@pytest.fixture(scope="module")
def models(tiny_models):
    return tiny_models


@pytest.fixture(scope="module")
def pipeline(models):
    return CompletionPipeline.from_pretrained(models, "cpu")


@pytest.fixture(scope="module")
def scan(kitti_seq):
    points = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")[:, :3]
    labels = KITTI.taxonomy.to_learning(sk.read_point_labels(kitti_seq / "labels" / "000000.label"))
    return points, labels


def test_complete_keeps_observed_structure_and_is_seeded(pipeline, scan):
    points, labels = scan
    a = pipeline.complete(points, labels, SamplingOptions(3, 3, seed=1))
    assert a.grid.shape == KITTI.grid and a.grid.dtype == np.uint8 and set(a.timings_ms) == STAGES
    observed_cells = vz.coarse_occupancy(vz.occupancy(points, KITTI), KITTI)
    assert a.split_grid[observed_cells].all()  # the structure stage keeps every observed-occupied cell
    b = pipeline.complete(points, labels, SamplingOptions(3, 3, seed=1))
    assert np.array_equal(a.grid, b.grid) and np.array_equal(a.split_grid, b.split_grid)
    c = pipeline.complete(points, labels, SamplingOptions(3, 3, seed=2))
    assert not np.array_equal(a.split_grid, c.split_grid)
    unlabeled = pipeline.complete(points, None, SamplingOptions(3, 3, seed=1), segment=False)
    assert unlabeled.split_grid[observed_cells].all() and (unlabeled.observed[unlabeled.observed > 0] == 255).all()
    segmented = pipeline.complete(points, None, SamplingOptions(3, 3, seed=1))  # the front end labels the hits
    hits = segmented.observed > 0
    assert np.array_equal(hits, unlabeled.observed > 0) and (segmented.observed[hits] < KITTI.num_classes).all()
    assert "segment" in segmented.timings_ms


@pytest.mark.parametrize("conditioning", ["blend", "both"])
def test_tristate_blending_keeps_carved_cells_free(pipeline, scan, conditioning):
    points, labels = scan
    result = pipeline.complete(points, labels, SamplingOptions(3, 3, "tristate", seed=0, conditioning=conditioning))
    state = coarse_state_of_scan(points, KITTI)
    assert not result.split_grid[state == carving.FREE].any()
    assert result.split_grid[state == carving.OCCUPIED].all()


def test_samples_give_uncertainty(pipeline, scan):
    points, labels = scan
    result = pipeline.complete(points, labels, SamplingOptions(2, 2, seed=0, num_samples=2))
    assert result.uncertainty is not None and result.uncertainty.shape == KITTI.grid
    assert 0.0 <= result.uncertainty.min() and result.uncertainty.max() <= 0.5


def test_generate_and_extend(pipeline):
    scene = pipeline.generate(seed=3, structure_steps=2, latent_steps=2)
    assert scene.grid.shape == KITTI.grid
    extended = pipeline.extend(scene.grid, 128, seed=0, structure_steps=2, latent_steps=2)
    kept = vz.block_any(scene.grid[128:] > 0, KITTI.coarse_factor)
    assert np.array_equal(extended.split_grid[:16], kept)  # the known half, occupied and empty cells alike
    with pytest.raises(DataFormatError, match="multiple of 8"):
        pipeline.extend(scene.grid, 3)


def test_generate_on_a_given_structure_fills_only_its_cells(pipeline):
    structure = np.zeros(KITTI.coarse, dtype=bool)
    structure[4:20, 8:12, :2] = True  # a strip of ground
    scene = pipeline.generate(seed=1, latent_steps=2, structure=structure)
    assert np.array_equal(scene.split_grid, structure)
    occupied = vz.block_any((scene.grid > 0) & (scene.grid != IGNORE), KITTI.coarse_factor)
    assert occupied.any() and not occupied[~structure].any()
    assert np.array_equal(scene.grid, pipeline.generate(seed=1, latent_steps=2, structure=structure).grid)
    with pytest.raises(DataFormatError, match="split grid"):
        pipeline.generate(structure=structure[:-1])


def test_bad_input(pipeline, scan):
    points, labels = scan
    with pytest.raises(DataFormatError, match="no points"):
        pipeline.complete(np.zeros((0, 3)))
    with pytest.raises(DataFormatError, match="NaN"):
        pipeline.complete(np.full((10, 3), np.nan))
    with pytest.raises(DataFormatError, match="one learning id per point"):
        pipeline.complete(points, labels[:-1])
    with pytest.raises(DataFormatError, match="beyond max_range"):
        pipeline.complete(points * 1000.0, max_range=80.0)
    behind = np.array([[-5.0, 0.0, 0.0], [-10.0, 2.0, 0.0]])  # finite, in range, outside the forward volume
    result = pipeline.complete(behind, None, SamplingOptions(2, 2))
    assert any("generated unconditionally" in n for n in result.notes)
    noisy = np.concatenate([points, np.full((5, 3), np.nan)])
    assert any("non-finite" in n for n in pipeline.complete(noisy, None, SamplingOptions(2, 2)).notes)


def test_missing_stage_is_named(models, tmp_path):
    import shutil

    broken = tmp_path / "broken"
    shutil.copytree(models, broken)
    shutil.rmtree(broken / "latent")
    with pytest.raises(OlsdError, match="latent"):
        CompletionPipeline.from_pretrained(broken, "cpu")


def _sharing_dir(models: Path, root: Path, shared: dict[str, str]) -> Path:
    """root/own: the stages of `models` not in `shared` copied, the others named in stages.yaml."""
    import shutil

    import yaml

    own = root / "own"
    for stage in ("vae", "structure", "latent", "segment", "refine"):
        if stage not in shared:
            shutil.copytree(models / stage, own / stage)
    own.mkdir(parents=True, exist_ok=True)
    (own / "stages.yaml").write_text(yaml.safe_dump(shared))
    return own


def test_a_model_dir_takes_stages_named_in_stages_yaml(models, pipeline, scan, tmp_path):
    import os

    rel = os.path.relpath(models, tmp_path / "own")
    own = _sharing_dir(models, tmp_path, {s: f"{rel}/{s}" for s in ("vae", "latent", "segment")})
    shared = CompletionPipeline.from_pretrained(own, "cpu")
    assert shared.segmenter is not None and shared.refiner is not None  # the head's upstream checksums match
    points, _ = scan
    a = shared.complete(points, None, SamplingOptions(2, 2, seed=3))
    b = pipeline.complete(points, None, SamplingOptions(2, 2, seed=3))
    assert "refine" in a.timings_ms and np.array_equal(a.grid, b.grid)
    assert not shared.vae.patch_decoder.low_precision  # float32 unless defaults.yaml asks for bf16
    (own / "defaults.yaml").write_text("decoder_bf16: true\n")
    low = CompletionPipeline.from_pretrained(own, "cpu")
    assert low.vae.patch_decoder.low_precision == bf16_supported(torch.device("cpu"))
    c = low.complete(points, None, SamplingOptions(2, 2, seed=3))
    assert c.grid.shape == a.grid.shape and (c.grid[a.grid > 0] > 0).mean() > 0.95


def test_front_end_fill_adds_the_front_ends_completion_where_the_decoded_one_is_empty(models, pipeline, scan,
                                                                                     tmp_path):
    import os

    from olsd_ros.checkpoint import CheckpointError
    from olsd_ros.grid.observation import fill_unseen

    rel = os.path.relpath(models, tmp_path / "own")
    own = _sharing_dir(models, tmp_path, {s: f"{rel}/{s}" for s in ("vae", "structure", "latent", "segment",
                                                                     "refine")})
    (own / "defaults.yaml").write_text("front_end_fill: true\n")
    with pytest.raises(CheckpointError, match="front_end_fill"):  # the head was trained on unfilled inputs
        CompletionPipeline.from_pretrained(own, "cpu")
    (own / "stages.yaml").write_text((own / "stages.yaml").read_text().replace(f"refine: {rel}/refine\n", ""))
    filled = CompletionPipeline.from_pretrained(own, "cpu")
    points, _ = scan
    a = filled.complete(points, None, SamplingOptions(2, 2, seed=3))
    b = pipeline.complete(points, None, SamplingOptions(2, 2, seed=3), refine=False)
    hits, front = pipeline.segmenter.label_and_complete(vz.occupancy(points, KITTI))
    assert np.array_equal(hits, pipeline.segmenter.label_hits(vz.occupancy(points, KITTI)))
    want = fill_unseen(torch.from_numpy(b.grid)[None], b.visibility, front)[0][0].numpy()
    assert np.array_equal(a.grid, want) and (a.grid != b.grid).any()
    assert np.array_equal(a.filled, a.grid != b.grid) and b.filled is None  # what the cache stores
    assert not a.grid[a.visibility == carving.FREE].any()
    (own / "defaults.yaml").write_text("front_end_fill: 1\n")
    with pytest.raises(OlsdError, match="front_end_fill must be true or false"):
        CompletionPipeline.from_pretrained(own, "cpu")


def test_a_model_dirs_carving_margin_reaches_every_carving(models, scan, tmp_path):
    """defaults.yaml's carving_margin is the pipeline's carving (applied and in the features), the refine head
    trained on the other margin is refused by name, and an unknown rule names the file."""
    import shutil

    from olsd_ros.models_dir import carving_margin
    from olsd_ros.refine.pretrained import upstream_checksums

    local = tmp_path / "models"
    shutil.copytree(models, local)
    assert carving_margin(local) == "voxel" and "carving_margin" not in upstream_checksums(local)
    (local / "defaults.yaml").write_text("carving_margin: grazing\nstructure_steps: 2\nlatent_steps: 2\n")
    assert upstream_checksums(local)["carving_margin"] == "grazing"
    with pytest.raises(OlsdError, match="carving_margin"):  # the head saw completions of the voxel carving
        CompletionPipeline.from_pretrained(local, "cpu")
    shutil.rmtree(local / "refine")
    pipe = CompletionPipeline.from_pretrained(local, "cpu")
    points, _ = scan
    result = pipe.complete(points, None, SamplingOptions(seed=1), segment=False)
    hits = vz.occupancy(points, KITTI)
    grazing = carving.fine_tri_state(points, KITTI, margin="grazing") == carving.FREE
    voxel = carving.fine_tri_state(points, KITTI) == carving.FREE
    assert grazing.sum() < voxel.sum() and not result.grid[grazing & ~hits].any()
    assert result.grid[voxel & ~grazing & ~hits].any()  # what only the voxel margin carves is free to complete
    (local / "defaults.yaml").write_text("carving_margin: wide\nstructure_steps: 2\nlatent_steps: 2\n")
    with pytest.raises(OlsdError, match="defaults.yaml: carving_margin 'wide'"):
        CompletionPipeline.from_pretrained(local, "cpu")


@pytest.mark.parametrize("fault", ["missing folder", "also own", "not a mapping"])
def test_a_bad_stages_yaml_is_named(models, tmp_path, fault):
    import os

    rel = os.path.relpath(models, tmp_path / "own")
    shared = {"vae": f"{rel}/nothing"} if fault == "missing folder" else {"vae": f"{rel}/vae"}
    own = _sharing_dir(models, tmp_path, shared)
    if fault == "also own":
        import shutil

        shutil.copytree(models / "vae", own / "vae")
    if fault == "not a mapping":
        (own / "stages.yaml").write_text("- vae\n")
    with pytest.raises(OlsdError, match="stages.yaml"):
        CompletionPipeline.from_pretrained(own, "cpu")


def test_cli_complete_generate_extend(models, kitti_seq, tmp_path):
    out = tmp_path / "000000.label"
    assert main(["complete", str(kitti_seq / "velodyne" / "000000.bin"), "--labels",
                 str(kitti_seq / "labels" / "000000.label"), "--model", str(models), "--out", str(out),
                 "--structure-steps", "2", "--latent-steps", "2", "--png", str(tmp_path / "c.png")]) == 0
    raw = sk.read_voxel_labels(out, KITTI.grid)
    assert set(np.unique(raw).tolist()) <= set(KITTI.taxonomy.learning_map_inv.values())
    assert (tmp_path / "c.png").stat().st_size > 1000
    gen = tmp_path / "gen.label"
    assert main(["generate", "--model", str(models), "--out", str(gen), "--structure-steps", "2",
                 "--latent-steps", "2"]) == 0
    assert main(["extend", str(gen), "--shift-x", "64", "--model", str(models), "--out", str(tmp_path / "x.label"),
                 "--structure-steps", "2", "--latent-steps", "2"]) == 0
    given = tmp_path / "given.label"
    assert main(["generate", "--model", str(models), "--out", str(given), "--latent-steps", "2",
                 "--structure-from", str(gen)]) == 0
    layout = vz.block_any(sk.read_voxel_labels(gen, KITTI.grid) > 0, KITTI.coarse_factor)
    filled = vz.block_any(sk.read_voxel_labels(given, KITTI.grid) > 0, KITTI.coarse_factor)
    assert filled.any() and not filled[~layout].any()  # only the given scene's coarse cells are filled
    assert main(["complete", str(tmp_path / "missing.bin"), "--model", str(models), "--out", str(out)]) == 2


def test_cli_complete_min_range_drops_the_platform(models, kitti_seq, tmp_path, monkeypatch, capsys):
    seen = []
    original = CompletionPipeline.complete

    def spy(self, points, labels=None, *args, **kwargs):
        seen.append((points, labels))
        return original(self, points, labels, *args, **kwargs)

    monkeypatch.setattr(CompletionPipeline, "complete", spy)
    scan = kitti_seq / "velodyne" / "000000.bin"
    assert main(["complete", str(scan), "--labels", str(kitti_seq / "labels" / "000000.label"), "--model",
                 str(models), "--out", str(tmp_path / "c.label"), "--min-range", "8"]) == 0
    assert "within --min-range 8.0 m" in capsys.readouterr().out
    points, labels = seen[-1]
    assert (np.linalg.norm(points, axis=1) > 8).all() and len(labels) == len(points)
    assert (np.linalg.norm(sk.read_scan(scan)[:, :3], axis=1) <= 8).any()  # there were near points to drop


def test_semantics_on_a_given_structure(pipeline, scan):
    points, labels = scan
    given = vz.coarse_occupancy(vz.occupancy(points, KITTI), KITTI)
    given[20:, :4] = True  # cells the scan did not hit
    result = pipeline.complete(points, labels, SamplingOptions(2, 2, seed=0), structure=given)
    produced = vz.coarse_occupancy(result.grid > 0, KITTI)
    assert not produced[~given].any()  # voxels only inside the given structure
    assert "structure" not in result.timings_ms and {"graph", "latent", "decode"} <= set(result.timings_ms)
    np.testing.assert_array_equal(result.split_grid, given)
    with pytest.raises(DataFormatError, match="split grid"):
        pipeline.complete(points, labels, structure=np.zeros((4, 4, 4), dtype=bool))


def test_zero_steps_take_the_model_dirs_default(models, scan, tmp_path):
    import shutil

    from olsd_ros.models_dir import FALLBACK_STEPS, default_steps

    points, labels = scan
    assert default_steps(models) == (FALLBACK_STEPS, FALLBACK_STEPS)  # no defaults.yaml
    local = tmp_path / "models"
    shutil.copytree(models, local)
    (local / "defaults.yaml").write_text("structure_steps: 3\nlatent_steps: 2\n")
    assert default_steps(local) == (3, 2)
    pipe = CompletionPipeline.from_pretrained(local, "cpu")
    resolved = pipe.complete(points, labels, SamplingOptions(0, 0, seed=1))
    explicit = pipe.complete(points, labels, SamplingOptions(3, 2, seed=1))
    assert np.array_equal(resolved.grid, explicit.grid)
    assert "DDIM steps 3 + 2 (the model dir's default)" in resolved.notes
    assert not any("default" in n for n in explicit.notes)
    (local / "defaults.yaml").write_text("structure_steps: three\n")
    with pytest.raises(OlsdError, match="defaults.yaml: needs integer structure_steps and latent_steps"):
        default_steps(local)
    with pytest.raises(OlsdError, match="steps must be >= 0"):
        SamplingOptions(-1, 1)
    shipped = [default_steps(KITTI_MODELS), default_steps(KITTI_MODELS.parent / "indoor")]
    assert shipped == [(1, 1), (3, 3)]


def test_generation_takes_its_own_default_steps(models, tmp_path):
    import shutil

    from olsd_ros.models_dir import GENERATION_FALLBACK_STEPS, generation_steps

    assert generation_steps(models) == (GENERATION_FALLBACK_STEPS, GENERATION_FALLBACK_STEPS)  # no defaults.yaml
    local = tmp_path / "models"
    shutil.copytree(models, local)
    (local / "defaults.yaml").write_text("structure_steps: 1\nlatent_steps: 1\n"
                                         "generation_structure_steps: 3\ngeneration_latent_steps: 2\n")
    pipe = CompletionPipeline.from_pretrained(local, "cpu")
    assert (pipe.default_steps, pipe.generation_steps) == ((1, 1), (3, 2))
    resolved, explicit = pipe.generate(seed=4), pipe.generate(seed=4, structure_steps=3, latent_steps=2)
    assert np.array_equal(resolved.grid, explicit.grid)
    assert "DDIM steps 3 + 2 (the model dir's default)" in resolved.notes
    assert not np.array_equal(resolved.grid, pipe.generate(seed=4, structure_steps=1, latent_steps=1).grid)
    (local / "defaults.yaml").write_text("generation_structure_steps: 3\n")
    with pytest.raises(OlsdError, match="needs integer generation_structure_steps and generation_latent_steps"):
        generation_steps(local)

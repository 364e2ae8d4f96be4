"""The refinement head: an untrained head returns the completion, the loss reads only voxels the scan did not
carve, a short run learns a systematic correction, the head never breaks the observation law in the pipeline,
a head grown to read the decoder's evidence starts as the head it grew from and learns from that evidence,
and a head trained on other upstream models (or its cache, or a cache without the evidence it reads) is refused
with a message saying what to do."""

import shutil

import numpy as np
import pytest
import torch
import torch.nn.functional as F
import yaml

from olsd_ros.checkpoint import CheckpointError
from olsd_ros.grid.carving import FREE, OCCUPIED, UNKNOWN
from olsd_ros.options import SamplingOptions
from olsd_ros.pipeline import CompletionPipeline
from olsd_ros.refine import model as refine_model
from olsd_ros.refine.cache import RefineCacheError, build_refine_cache
from olsd_ros.refine.model import RefineHead, observed
from olsd_ros.refine.task import refine_loss
from olsd_ros.taxonomy import IGNORE

SHAPE = (1, 16, 16, 8)


def random_inputs(seed: int) -> tuple[torch.Tensor, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    completion = torch.randint(0, 20, SHAPE, generator=g).to(torch.uint8)
    visibility = torch.randint(0, 3, SHAPE, generator=g).to(torch.uint8)
    return completion, visibility


def test_candidates_are_the_uncarved_voxels_near_the_surfaces():
    head = RefineHead(8, 20, channels=(4, 8), groups=4, reach=2)
    completion = torch.zeros(SHAPE, dtype=torch.uint8)
    completion[0, 8, 8, 4] = 13
    visibility = torch.full(SHAPE, UNKNOWN, dtype=torch.uint8)
    visibility[0, 8, 9, 4] = FREE
    expected = torch.zeros(SHAPE, dtype=torch.bool)
    expected[0, 6:11, 6:11, 3:6] = True
    expected[0, 8, 9, 4] = False
    assert torch.equal(head.candidates(completion, visibility), expected)


def test_untrained_head_keeps_the_completion():
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(4, 8), groups=4)
    completion, visibility = random_inputs(1)
    out = head.refine(completion, visibility)
    carved = visibility == FREE
    assert (out[carved] == 0).all()
    assert torch.equal(out[~carved], completion[~carved])


def test_ignore_input_is_occupied_but_carries_no_prior():
    head = RefineHead(8, 20, channels=(4, 8), groups=4)
    completion = torch.full(SHAPE, IGNORE, dtype=torch.uint8)
    visibility = torch.full(SHAPE, UNKNOWN, dtype=torch.uint8)
    logits = head.voxel_logits(completion, visibility, visibility == UNKNOWN)
    features = torch.relu(head.lifted(head.classes(completion), visibility))
    assert torch.allclose(logits, head.classifier(features))


def test_loss_reads_only_uncarved_scored_voxels():
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(4, 8), groups=4)
    completion, visibility = random_inputs(2)
    target = torch.randint(0, 20, SHAPE, generator=torch.Generator().manual_seed(3)).to(torch.uint8)
    target[0, 0, 0, 0] = IGNORE
    base = refine_loss(head, completion, visibility, target)
    changed = target.clone()
    changed[visibility == FREE] = (changed[visibility == FREE] + 1) % 20
    changed[0, 0, 0, 0] = IGNORE
    assert torch.allclose(refine_loss(head, completion, visibility, changed), base)
    idx = tuple(torch.nonzero((visibility != FREE) & (target != IGNORE))[0])
    changed[idx] = (int(changed[idx]) + 1) % 20
    assert not torch.allclose(refine_loss(head, completion, visibility, changed), base)


def test_a_crop_without_scored_voxels_gives_the_keep_term_alone():
    """No scored candidate (an unseen corner): the loss is finite, the keep term only, and its gradient too."""
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(4, 8), groups=4)
    completion, visibility = random_inputs(4)
    completion[completion == IGNORE] = 3
    target = torch.full(SHAPE, IGNORE, dtype=torch.uint8)
    assert refine_loss(head, completion, visibility, target).item() == 0.0
    loss = refine_loss(head, completion, visibility, target, torch.ones(20), keep_weight=0.5)
    loss.backward()
    assert torch.isfinite(loss) and loss.item() > 0
    assert all(torch.isfinite(p.grad).all() for p in head.parameters() if p.grad is not None)


def test_keep_term_pulls_unscored_candidates_toward_the_completion():
    """keep_weight adds CE toward the completion's class where the target is IGNORE: 0 leaves the loss as it
    was; > 0 adds keep_weight x that CE."""
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(4, 8), groups=4)
    completion, visibility = random_inputs(1)
    completion[completion == IGNORE] = 3
    target = torch.randint(0, 20, SHAPE, generator=torch.Generator().manual_seed(3)).to(torch.uint8)
    target[:, :, :8] = IGNORE  # half the scene unscored
    base = refine_loss(head, completion, visibility, target)
    assert torch.allclose(refine_loss(head, completion, visibility, target, keep_weight=0.0), base)
    kept = refine_loss(head, completion, visibility, target, keep_weight=0.5)
    near = head.candidates(completion, visibility)
    unscored = near & (target == IGNORE)
    logits = head.voxel_logits(completion, visibility, unscored)
    expected = base + 0.5 * F.cross_entropy(logits, completion[unscored].long())
    assert torch.allclose(kept, expected, atol=1e-6) and kept > base
    emptied = torch.where(completion > 0, 0, completion).to(torch.uint8)  # as if a fill had added every voxel
    toward_empty = refine_loss(head, completion, visibility, target, keep_weight=0.5, keep=emptied)
    expected = base + 0.5 * F.cross_entropy(logits, emptied[unscored].long())
    assert torch.allclose(toward_empty, expected, atol=1e-6) and not torch.allclose(toward_empty, kept)


def test_a_short_run_learns_a_systematic_correction():
    """The completion calls every unobserved car voxel (class 1) 'road' (9); the head learns to undo it."""
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(8, 16), groups=4)
    opt = torch.optim.Adam(head.parameters(), lr=0.02)
    g = torch.Generator().manual_seed(0)

    def batch() -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        target = torch.where(torch.rand(SHAPE, generator=g) < 0.5, 1, 13).to(torch.uint8)
        target[..., 0] = 9
        visibility = torch.full(SHAPE, UNKNOWN, dtype=torch.uint8)
        completion = torch.where(target == 1, 9, target).to(torch.uint8)
        return completion, visibility, target

    def car_recall() -> float:
        completion, visibility, target = batch()
        out = head.refine(completion, visibility)
        return float((out[target == 1] == 1).float().mean())

    assert car_recall() == 0.0
    for _ in range(60):
        loss = refine_loss(head, *batch())
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert car_recall() > 0.9


def test_head_grown_to_read_evidence_starts_as_the_head_it_grew_from():
    torch.manual_seed(0)
    old = RefineHead(8, 20, channels=(4, 8), groups=4)
    with torch.no_grad():
        for w in old.parameters():
            w.add_(0.3 * torch.randn_like(w))  # a "trained" head, not the identity start
    new = RefineHead(8, 20, channels=(4, 8), groups=4, evidence=2)
    missing, unexpected = new.load_state_dict(old.state_dict(), strict=False)
    assert not unexpected and set(missing) == set(new.optional_keys) and new.optional_keys
    completion, visibility = random_inputs(5)
    evidence = torch.randint(0, 256, (*SHAPE, 2), generator=torch.Generator().manual_seed(5)).to(torch.uint8)
    assert torch.equal(new.refine(completion, visibility, evidence), old.refine(completion, visibility))
    with pytest.raises(ValueError, match="evidence"):
        new.refine(completion, visibility)


def test_a_short_run_learns_from_the_decoders_evidence():
    """Every voxel of the completion is 'road'; only the evidence says which are truly occupied."""
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(8, 16), groups=4, evidence=2, prior=0.0)
    opt = torch.optim.Adam(head.parameters(), lr=0.02)
    g = torch.Generator().manual_seed(1)

    def batch() -> tuple[torch.Tensor, ...]:
        occupied = torch.rand(SHAPE, generator=g) < 0.5
        target = torch.where(occupied, 9, 0).to(torch.uint8)
        p_occ = torch.where(occupied, 200, 60).to(torch.uint8)
        evidence = torch.stack([p_occ, p_occ], -1)
        return torch.full(SHAPE, 9, dtype=torch.uint8), torch.full(SHAPE, UNKNOWN, dtype=torch.uint8), target, evidence

    def accuracy() -> float:
        completion, visibility, target, evidence = batch()
        return float((head.refine(completion, visibility, evidence) == target).float().mean())

    assert accuracy() < 0.7
    for _ in range(80):
        completion, visibility, target, evidence = batch()
        loss = refine_loss(head, completion, visibility, target, evidence=evidence)
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert accuracy() > 0.95


def test_observed_keeps_hits_occupied():
    completion, visibility = random_inputs(4)
    completion[completion == 0] = 5
    refined = torch.zeros_like(completion)
    out = observed(refined, completion, visibility)
    assert (out[visibility == OCCUPIED] > 0).all()
    assert (out[visibility != OCCUPIED] == 0).all()


def test_pipeline_refines_within_the_observation(tiny_models, kitti_seq):
    pipeline = CompletionPipeline.from_pretrained(tiny_models, "cpu")
    assert pipeline.refiner is not None
    from olsd_ros.data import semantickitti as sk

    xyz = sk.read_scan(kitti_seq / "velodyne" / "000000.bin")[:, :3]
    c = pipeline.complete(xyz, None, SamplingOptions(1, 1))
    assert "refine" in c.timings_ms
    assert (c.grid[c.visibility == OCCUPIED] > 0).all()
    assert (c.grid[(c.visibility == FREE)] == 0).all()
    plain = pipeline.complete(xyz, None, SamplingOptions(1, 1), refine=False)
    assert "refine" not in plain.timings_ms and plain.evidence is None
    told = pipeline.complete(xyz, None, SamplingOptions(1, 1), refine=False, evidence=True)
    assert told.evidence.shape == (*told.grid.shape, 2) and told.evidence.dtype == np.uint8
    p_occ, p_top = told.evidence[..., 0].astype(int), told.evidence[..., 1].astype(int)
    assert (p_top <= p_occ + 1).all() and (p_occ > 0).any()  # a class's share of the occupied probability
    decoded_empty = (p_occ < 128) & (told.visibility == UNKNOWN)
    assert (told.grid[decoded_empty & (p_occ == 0)] == 0).all()  # outside decoded patches: nothing invented


def test_head_of_other_upstream_models_is_refused(tiny_models, tmp_path):
    models = tmp_path / "models"
    shutil.copytree(tiny_models, models)
    config = models / "refine" / "config.yaml"
    meta = yaml.safe_load(config.read_text())
    meta["model"]["upstream"]["latent"] = "0" * 64
    config.write_text(yaml.safe_dump(meta))
    with pytest.raises(CheckpointError, match="latent.*retrain it"):
        CompletionPipeline.from_pretrained(models, "cpu")


def test_cache_of_other_models_is_refused(tiny_models, tmp_path):
    cache = tiny_models.parent / "refine_cache"
    copy = tmp_path / "cache"
    shutil.copytree(cache, copy)
    index = yaml.safe_load((copy / "index.yaml").read_text())
    index["upstream"]["structure"] = "f" * 64
    (copy / "index.yaml").write_text(yaml.safe_dump(index))
    with pytest.raises(RefineCacheError, match="other models"):
        build_refine_cache(tiny_models, tiny_models.parent / "data", ["00"], copy)
    with np.load(next(cache.glob("*/*.npz"))) as z:
        assert z["completion"].shape == z["visibility"].shape == z["target"].shape == (256, 256, 32)


def test_cache_without_evidence_is_refused_for_a_head_that_reads_it(tiny_models, tmp_path):
    copy = tmp_path / "cache"
    shutil.copytree(tiny_models.parent / "refine_cache", copy)
    with pytest.raises(RefineCacheError, match="no decoder evidence.*new folder"):
        build_refine_cache(tiny_models, tiny_models.parent / "data", ["00"], copy, evidence=True)
    fresh = tmp_path / "fresh"
    build_refine_cache(tiny_models, tiny_models.parent / "data", ["00"], fresh, evidence=True, progress=False)
    with np.load(next(fresh.glob("*/*.npz"))) as z:
        assert z["evidence"].shape == (*z["completion"].shape, 2)


def test_cache_of_a_filled_pipeline_keeps_the_fill_out_of_the_keep_target(tiny_models, tmp_path):
    from olsd_ros.refine.dataset import RefinePairs
    from olsd_ros.refine.pretrained import upstream_checksums

    filled = tmp_path / "filled"
    filled.mkdir()
    (filled / "stages.yaml").write_text(
        "".join(f"{s}: {tiny_models / s}\n" for s in ("vae", "structure", "latent", "segment")))
    (filled / "defaults.yaml").write_text("front_end_fill: true\n")
    cache = tmp_path / "cache"
    build_refine_cache(filled, tiny_models.parent / "data", ["00"], cache, progress=False)
    upstream = upstream_checksums(filled)
    assert upstream["front_end_fill"] == "true" and yaml.safe_load((cache / "index.yaml").read_text())["upstream"] \
        == upstream
    with pytest.raises(RefineCacheError, match="other models"):  # the unfilled pipeline's head cannot use it
        RefinePairs(cache, ["00"], upstream_checksums(tiny_models), augment=False)
    pairs = RefinePairs(cache, ["00"], upstream, augment=False)
    completion, _, _, keep = pairs[0]
    with np.load(pairs.files[0]) as z:
        mask = torch.from_numpy(z["filled"])
    assert mask.any() and (completion[mask] > 0).all()
    assert torch.equal(keep, torch.where(mask, 0, completion).to(torch.uint8))


def test_threshold_sweep_scores_what_the_head_gives(tiny_models, capsys):
    """At the head's own threshold the sweep scores exactly head.refine; a lower threshold only adds occupied
    voxels, so its recall is never lower; the CLI prints one row per threshold after the input's."""
    from olsd_ros.cli.main import main
    from olsd_ros.eval.metrics import SSCConfusion
    from olsd_ros.refine.dataset import RefinePairs
    from olsd_ros.refine.evaluate import threshold_scores
    from olsd_ros.refine.pretrained import load_head

    head, upstream = load_head(tiny_models / "refine")
    cache = tiny_models.parent / "refine_cache"
    scores = threshold_scores(head, upstream, cache, ["00", "01"], [0.05, head.threshold, 0.95], progress=False)
    confusion = SSCConfusion(head.num_classes)
    pairs = RefinePairs(cache, ["00", "01"], upstream, augment=False)
    for i in range(len(pairs)):  # not `for .. in pairs`: virtual indices wrap around and never end
        completion, visibility, target, keep = pairs[i]
        assert torch.equal(keep, completion)  # no front-end fill in this cache: the keep term keeps the input
        c, v = completion[None], visibility[None]
        confusion.add(observed(head.refine(c, v), c, v).numpy(), target[None].numpy())
    assert scores[head.threshold]["iou_completion"] == pytest.approx(confusion.scores()["iou_completion"])
    assert scores[head.threshold]["miou"] == pytest.approx(confusion.scores()["miou"])
    assert scores[0.05]["recall"] >= scores[head.threshold]["recall"] >= scores[0.95]["recall"]
    assert main(["refine", "eval", "--head", str(tiny_models), "--cache", str(cache), "--sequences", "00",
                 "--thresholds", "0.3", "0.7", "--quiet"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ")][1:]  # after the header
    assert [r.split("|")[1].strip() for r in rows] == ["input completion", "0.3", "0.7"]
    with pytest.raises(RefineCacheError, match="other models"):
        threshold_scores(head, {**upstream, "vae": "0" * 64}, cache, ["00"], [0.5], progress=False)


def test_mirrored_probabilities_are_mirror_equivariant():
    """Averaged with the mirror image's view, the refinement of a mirrored scene is the mirrored refinement."""
    torch.manual_seed(0)
    head = RefineHead(8, 20, channels=(4, 8), groups=4, prior=0.5)
    completion, visibility = random_inputs(7)
    plain = head.decide(completion, visibility, *head.candidate_probabilities(completion, visibility), 0.5)
    one = head.decide(completion, visibility, *head.candidate_probabilities(completion, visibility, mirror=True), 0.5)
    c, v = completion.flip(2), visibility.flip(2)
    other = head.decide(c, v, *head.candidate_probabilities(c, v, mirror=True), 0.5)
    assert torch.equal(other, one.flip(2))
    assert not torch.equal(head.decide(c, v, *head.candidate_probabilities(c, v), 0.5), plain.flip(2))


@pytest.mark.parametrize(("mirror", "evidence"), [(False, 0), (True, 0), (True, 2)])
def test_refine_in_chunks_decides_as_one_pass(monkeypatch, mirror, evidence):
    """refine classifies its candidates a chunk at a time; its output is decide's on the probabilities of all
    candidates at once, with a chunk far smaller than their count (a last, partial chunk included)."""
    torch.manual_seed(2)
    head = RefineHead(8, 20, channels=(4, 8), groups=4, prior=0.5, evidence=evidence, mirror=mirror)
    with torch.no_grad():
        for p in head.parameters():
            p.add_(0.3 * torch.randn_like(p))  # away from the untrained head, which keeps its input
    completion, visibility = random_inputs(5)
    ev = torch.randint(0, 256, (*SHAPE, 2), generator=torch.Generator().manual_seed(6)).to(torch.uint8)
    ev = ev if evidence else None
    whole = head.decide(completion, visibility, *head.candidate_probabilities(completion, visibility, ev, mirror))
    voxels = head.candidates(completion, visibility)
    assert int(voxels.sum()) > 10 * 37 and int(voxels.sum()) % 37
    monkeypatch.setattr(refine_model, "ROW_CHUNK", 37)
    chunked = head.refine(completion, visibility, ev)
    assert torch.equal(chunked, whole)
    assert not torch.equal(chunked[voxels], completion[voxels])  # the head changed something


def test_mirrored_logits_are_those_of_the_mirror_image():
    """The mirrored view reuses the input's candidate rows: each row's logits are those the head gives the same
    voxel in the flipped scene (evidence read too)."""
    torch.manual_seed(1)
    head = RefineHead(8, 20, channels=(4, 8), groups=4, prior=0.5, evidence=2)
    with torch.no_grad():
        for w in (*head.evidence_embed.parameters(), *head.evidence_logits.parameters()):
            w.normal_()
    completion, visibility = random_inputs(3)
    evidence = torch.randint(0, 256, (*SHAPE, 2), generator=torch.Generator().manual_seed(4)).to(torch.uint8)
    voxels = head.candidates(completion, visibility)
    with torch.no_grad():
        mirrored = head.voxel_logits(completion, visibility, voxels, evidence, mirrored=True)
        flipped = head.voxel_logits(completion.flip(2), visibility.flip(2), voxels.flip(2), evidence.flip(2))
    on_grid = torch.zeros(*SHAPE, 20)
    on_grid[voxels.flip(2)] = flipped
    assert torch.allclose(mirrored, on_grid.flip(2)[voxels], atol=1e-5)
    assert not torch.allclose(mirrored, head.voxel_logits(completion, visibility, voxels, evidence), atol=1e-3)


def test_deeper_head_starts_from_a_three_level_heads_weights():
    """A four-level head takes every weight of a three-level one; only its fourth level keeps its random start."""
    old = RefineHead(8, 20, channels=(4, 8, 12), groups=4)
    new = RefineHead(8, 20, channels=(4, 8, 12, 16), groups=4)
    missing, unexpected = new.load_state_dict(old.state_dict(), strict=False)
    assert not unexpected and set(missing) == set(new.optional_keys)
    assert {k.split(".")[2] for k in new.optional_keys} == {"2"}  # unet.downs.2 / unet.ups.2 only
    assert all(torch.equal(new.state_dict()[k], v) for k, v in old.state_dict().items())
    assert not RefineHead(8, 20, channels=(4, 8, 12), groups=4).optional_keys

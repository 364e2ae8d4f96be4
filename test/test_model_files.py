"""Damaged, foreign or hostile model files: start-up fails with an OlsdError / CheckpointError naming the file and
what to do, and weights are only ever read by safetensors (never unpickled). Each case damages a copy of the
shipped kitti models and loads it the way the node does (CompletionPipeline.from_pretrained)."""

from __future__ import annotations

import pickle
import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
import torch
import yaml

from olsd_ros.checkpoint import CheckpointError, sha256_of
from olsd_ros.config import bf16_supported
from olsd_ros.errors import OlsdError
from olsd_ros.pipeline import CompletionPipeline

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "models" / "kitti"


@pytest.fixture
def models(tmp_path: Path) -> Path:
    """A private copy of the shipped kitti models (three stages)."""
    if not (SHIPPED / "latent" / "model.safetensors").is_file():
        pytest.fail(f"shipped models missing at {SHIPPED}")
    return shutil.copytree(SHIPPED, tmp_path / "kitti", ignore=shutil.ignore_patterns("examples"))


def edit_config(stage_dir: Path, change: Callable[[dict], None]) -> None:
    config = yaml.safe_load((stage_dir / "config.yaml").read_text())
    change(config)
    (stage_dir / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))


def reseal(stage_dir: Path) -> None:
    """Record the current weights' sha256 in the config, as a careless copy-and-edit would."""
    edit_config(stage_dir, lambda c: c["weights"].update(sha256=sha256_of(stage_dir / "model.safetensors")))


def truncate(path: Path, keep: float = 0.5) -> None:
    path.write_bytes(path.read_bytes()[: int(path.stat().st_size * keep)])


def flip_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) * 3 // 4] ^= 0x40
    path.write_bytes(bytes(data))


class Marker:
    """Unpickling this creates `path`: a stand-in for the code a malicious pickle would run."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def __reduce__(self) -> tuple:
        return (Path.touch, (self.path,))


def pickled_weights(stage_dir: Path) -> None:
    """A torch.save pickle renamed to model.safetensors, with a matching checksum."""
    torch.save({"weight": torch.zeros(2)}, stage_dir / "model.safetensors")
    reseal(stage_dir)


def raw_pickle(stage_dir: Path) -> None:
    """A plain pickle that would create a marker file if it were ever unpickled."""
    (stage_dir / "model.safetensors").write_bytes(pickle.dumps(Marker(stage_dir / "UNPICKLED")))
    reseal(stage_dir)


def other_vae_weights(models: Path) -> None:
    """Valid VAE weights that differ from the ones the latent model was trained on and do not claim to keep their
    encoder (the shipped VAE's decoder was trained on a frozen encoder: encoder_from; checksum resealed)."""
    flip_byte(models / "vae" / "model.safetensors")
    edit_config(models / "vae", lambda c: c["model"].pop("encoder_from", None))
    reseal(models / "vae")


def wrong_sizes(stage_dir: Path) -> None:
    edit_config(stage_dir, lambda c: c["model"].update(channels=[8, 16, 32]))


# name -> (damage(models dir), the file the message must name (relative), what the message must say)
FAULTS: dict[str, tuple[Callable[[Path], None], str, str]] = {
    "model dir missing": (lambda m: shutil.rmtree(m), "", r"lacks the stage\(s\) vae, structure, latent "
                                                         r"\(the directory does not exist\).*train them"),
    "stage dir missing": (lambda m: shutil.rmtree(m / "latent"), "latent/config.yaml",
                          r"lacks the stage\(s\) latent"),
    "config.yaml missing": (lambda m: (m / "vae" / "config.yaml").unlink(), "vae/config.yaml",
                            r"lacks the stage\(s\) vae"),
    "model.safetensors missing": (lambda m: (m / "structure" / "model.safetensors").unlink(),
                                  "structure/model.safetensors", "missing weights file; copy it back"),
    "weights truncated": (lambda m: truncate(m / "latent" / "model.safetensors"), "latent/model.safetensors",
                          r"sha256 \w+\.\.\. does not match .*truncated, corrupt.*restore both files"),
    "weights truncated, checksum resealed": (
        lambda m: (truncate(m / "vae" / "model.safetensors", 0.9), reseal(m / "vae")), "vae/model.safetensors",
        r"unreadable safetensors file .*restore or re-save"),
    "weights header cut, checksum resealed": (
        lambda m: (truncate(m / "vae" / "model.safetensors", 0.0001), reseal(m / "vae")), "vae/model.safetensors",
        r"unreadable safetensors file"),
    "bit-flipped weights": (lambda m: flip_byte(m / "structure" / "model.safetensors"),
                            "structure/model.safetensors", r"sha256 \w+\.\.\. does not match"),
    "config is a list": (lambda m: (m / "vae" / "config.yaml").write_text("- stage\n- vae\n"), "vae/config.yaml",
                         r"expected a mapping .*got list; restore"),
    "config empty": (lambda m: (m / "vae" / "config.yaml").write_text(""), "vae/config.yaml",
                     r"expected a mapping .*got NoneType"),
    "config broken YAML": (lambda m: (m / "structure" / "config.yaml").write_text("stage: [structure\nspec: {"),
                           "structure/config.yaml", r"not valid YAML .*restore the file"),
    "config not text": (lambda m: (m / "latent" / "config.yaml").write_bytes(b"\xff\xfe\x00binary"),
                        "latent/config.yaml", r"not valid YAML"),
    "indoor VAE in a kitti model dir": (lambda m: edit_config(m / "vae", lambda c: c.update(spec="indoor")),
                                        "vae/config.yaml", r"made for the 'indoor' spec, expected 'kitti'; use"),
    "unknown spec": (lambda m: edit_config(m / "structure", lambda c: c.update(spec="mars")), "structure/config.yaml",
                     r"SpecError: unknown scene preset 'mars'"),
    "another stage's model": (lambda m: (shutil.rmtree(m / "structure"), shutil.copytree(m / "vae", m / "structure")),
                              "structure/config.yaml", r"holds a 'vae' model, expected 'structure'; put the"),
    "format_version from the future": (lambda m: edit_config(m / "latent", lambda c: c.update(format_version=2)),
                                       "latent/config.yaml", r"format_version 2 is newer .*update olsd_ros"),
    "format_version not an integer": (lambda m: edit_config(m / "vae", lambda c: c.update(format_version="1.0")),
                                      "vae/config.yaml", r"format_version '1.0' is not a positive integer"),
    "no checksum": (lambda m: edit_config(m / "vae", lambda c: c["weights"].pop("sha256")), "vae/config.yaml",
                    r"no weights.sha256 entry"),
    "weights entry not a mapping": (lambda m: edit_config(m / "vae", lambda c: c.update(weights="model.safetensors")),
                                    "vae/config.yaml", r"no weights.sha256 entry"),
    "weights file outside the stage dir": (
        lambda m: edit_config(m / "latent", lambda c: c["weights"].update(file="../vae/model.safetensors")),
        "latent/config.yaml", r"weights.file '../vae/model.safetensors' must be a file name inside"),
    "torch.save pickle as model.safetensors": (lambda m: pickled_weights(m / "vae"), "vae/model.safetensors",
                                               r"a pickle / torch.save file, not safetensors; weights are never "
                                               r"unpickled"),
    "plain pickle as model.safetensors": (lambda m: raw_pickle(m / "structure"), "structure/model.safetensors",
                                          r"a pickle / torch.save file"),
    "config sizes do not match the weights": (lambda m: wrong_sizes(m / "structure"), "structure/config.yaml",
                                              r"does not describe the weights beside it \(RuntimeError: .*restore"),
    "latent model trained on another VAE": (other_vae_weights, "vae",
                                            r"neither is nor keeps the encoder of the VAE this latent model"),
}


@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_damaged_model_files_fail_at_start_up_naming_the_file(models, fault):
    damage, file, message = FAULTS[fault]
    damage(models)
    with pytest.raises(OlsdError) as raised:
        CompletionPipeline.from_pretrained(models, "cpu")
    text = str(raised.value)
    assert str(models / file).rstrip("/") in text, text
    assert re.search(message, text), text
    assert not (models / "structure" / "UNPICKLED").exists()
    if file.endswith(("model.safetensors", "config.yaml")) and "lacks the stage" not in message:
        assert isinstance(raised.value, CheckpointError)


def test_a_kitti_pipeline_refuses_indoor_weights(models):
    with pytest.raises(CheckpointError, match=re.escape(str(models / "structure" / "config.yaml")) +
                       r": made for the 'kitti' spec, expected 'indoor'"):
        CompletionPipeline.from_pretrained(models, "cpu", spec_name="indoor")


def test_configs_saved_before_format_version_load_as_version_1(models):
    for stage in ("vae", "structure", "latent"):
        edit_config(models / stage, lambda c: c.pop("format_version"))
    assert CompletionPipeline.from_pretrained(models, "cpu", spec_name="kitti").spec.name == "kitti"


def test_shipped_models_load_without_any_unpickling(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("weights were unpickled")

    for module, name in ((torch, "load"), (pickle, "load"), (pickle, "loads"), (pickle, "Unpickler")):
        monkeypatch.setattr(module, name, refuse)
    pipeline = CompletionPipeline.from_pretrained(SHIPPED, "cpu")
    assert pipeline.spec.name == "kitti" and sum(p.numel() for p in pipeline.structure.unet.parameters()) > 1000


def test_the_ring32_models_load_with_their_head_on_the_vae_they_were_trained_on():
    ring32 = SHIPPED.parent / "ring32"
    pipeline = CompletionPipeline.from_pretrained(ring32, "cpu")  # refuses its head if a stage changed
    assert pipeline.refiner is not None and pipeline.segmenter is not None and pipeline.spec.name == "kitti"
    kitti = CompletionPipeline.from_pretrained(SHIPPED, "cpu")
    assert pipeline.vae.encoder_sha256() == kitti.vae.encoder_sha256()  # kitti's wider decoder kept this encoder
    assert kitti.vae.patch_decoder.low_precision == bf16_supported(torch.device("cpu"))  # kitti's decoder_bf16


def test_no_unpickling_call_anywhere_in_the_package():
    pattern = re.compile(r"\btorch\.load\b|\bimport pickle\b|\bpickle\.|\bjoblib\b|allow_pickle|\bjit\.load\b|"
                         r"\bdill\b|weights_only")
    hits = [f"{p.relative_to(ROOT)}:{n}" for p in sorted((ROOT / "olsd_ros").rglob("*.py"))
            for n, line in enumerate(p.read_text().splitlines(), 1) if pattern.search(line)]
    assert hits == []


def test_stage_dir_accepts_the_pipeline_folder(tmp_path):
    from olsd_ros.models_dir import stage_dir

    (tmp_path / "vae").mkdir()
    (tmp_path / "vae" / "config.yaml").write_text("stage: vae\n")
    assert stage_dir(tmp_path, "vae") == tmp_path / "vae"
    assert stage_dir(tmp_path / "vae", "vae") == tmp_path / "vae"
    assert stage_dir(tmp_path, "lmscnet") == tmp_path  # nothing there: the loader names the missing config


def test_the_bench_takes_the_baseline_a_model_dir_names_in_stages_yaml(tmp_path):
    from olsd_ros.bench.config import Scene

    own = tmp_path / "own"
    (own / "lmscnet").mkdir(parents=True)
    (own / "lmscnet" / "config.yaml").write_text("stage: lmscnet\n")
    shared = tmp_path / "shared"
    shared.mkdir()
    (shared / "stages.yaml").write_text("lmscnet: ../own/lmscnet\n")
    assert Path(Scene("kitti", str(own), "d", ("00",)).lmscnet) == own / "lmscnet"
    assert Path(Scene("kitti", str(shared), "d", ("00",)).lmscnet).resolve() == (own / "lmscnet").resolve()


def test_safetensors_whose_header_length_starts_like_a_pickle_load(tmp_path):
    """A safetensors file starts with its header length (u64 little-endian): 0x80 in the low byte is not a pickle."""
    from olsd_ros.checkpoint import load_model, save_model

    for n in range(200):
        state = {"w" * (n + 1): torch.ones(2)}
        stage = save_model(tmp_path / f"s{n}", state, {"stage": "segment", "spec": "kitti", "model": {}})
        if (stage / "model.safetensors").read_bytes()[0] == 0x80:
            break
    else:
        pytest.fail("no key length gave a header length with low byte 0x80")
    _, loaded = load_model(stage, "segment", "kitti")
    assert torch.equal(loaded["w" * (n + 1)], torch.ones(2))


def test_provenance_names_the_commit_of_a_git_clone():
    """Trained from a clone, a checkpoint records the clone's commit (it recorded 'unknown' for every model
    until 2026-12-18: the lookup started one folder above the clone)."""
    import subprocess

    from olsd_ros.checkpoint import git_revision

    root = Path(__file__).resolve().parents[1]
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True)
    if head.returncode:
        pytest.skip("the tests do not run from a git clone")
    assert re.fullmatch(r"[0-9a-f]{40}(-dirty)?", git_revision())
    assert git_revision().startswith(head.stdout.strip())


def test_every_committed_weights_file_matches_the_sha256_of_its_config():
    """Every stage dir under models/ (shipped pipelines, baselines, candidates in training) holds the weights its
    config names: not a Git LFS pointer, not a stale copy."""
    configs = sorted((ROOT / "models").rglob("config.yaml"))
    assert len(configs) >= 10
    for config in configs:
        weights = yaml.safe_load(config.read_text())["weights"]
        assert sha256_of(config.parent / weights["file"]) == weights["sha256"], config

"""`olsd eval --fused`: one scan fused scores exactly as the per-scan completion; a sequence fuses every scan,
the raw scans' map holds only what was hit (precision of the scans' own voxels); bad input is refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from olsd_ros.cli.main import main
from olsd_ros.errors import DataFormatError
from olsd_ros.eval.fused import RAW, evaluate_fused
from olsd_ros.eval.settings import EvalSettings
from olsd_ros.synth.writer import SynthOptions, synthesize


@pytest.fixture(scope="module")
def seq(tmp_path_factory) -> Path:
    return synthesize(tmp_path_factory.mktemp("synth"), 5, 1, SynthOptions("kitti", 4, 2), progress=False)[0]


def settings(seq: Path, models: Path, out: Path, **kw) -> EvalSettings:
    return EvalSettings(str(seq), str(out), "olsd", str(models), structure_steps=1, latent_steps=1, **kw)


def test_one_fused_scan_scores_as_its_per_scan_completion(seq, tiny_models, tmp_path):
    result = evaluate_fused(settings(seq, tiny_models, tmp_path, frames=1), progress=False)
    rows = result["rows"]
    assert result["scans_fused"] == 1 and result["truth"] == "voxels/*.label frames"
    assert rows["fused olsd"]["iou"] == pytest.approx(rows["per-scan olsd"]["iou"], abs=1e-12)
    assert rows["fused olsd"]["miou"] == pytest.approx(rows["per-scan olsd"]["miou"], abs=1e-12)
    assert rows["fused olsd"]["voxels"] == rows["per-scan olsd"]["voxels"] == result["scored_voxels"]
    assert rows[RAW]["miou"] is None and rows[RAW]["precision"] > 0.95  # hits are in their frame's truth


def test_a_sequence_through_the_cli(seq, tiny_models, tmp_path, capsys):
    argv = ["eval", str(seq), "--model", str(tiny_models), "--out", str(tmp_path), "--fused", "--quiet",
            "--structure-steps", "1", "--latent-steps", "1"]
    assert main(argv) == 0
    table = capsys.readouterr().out
    assert "| fused olsd |" in table and f"| {RAW} |" in table and "4 scans fused" in table
    result = json.loads((tmp_path / "fused.json").read_text())
    assert result["scans_fused"] == 4 and result["fusion_ms_median"] > 0 and (tmp_path / "fused.png").is_file()
    every = evaluate_fused(settings(seq, tiny_models, tmp_path / "half"), fuse_every=2, progress=False)
    assert every["scans_fused"] == 2 and every["scored_voxels"] == result["scored_voxels"]  # the truth takes all


def test_bad_input_is_refused(seq, tiny_models, tmp_path):
    with pytest.raises(DataFormatError, match="nor a SemanticKITTI sequence"):
        evaluate_fused(settings(tmp_path, tiny_models, tmp_path / "o"), progress=False)
    with pytest.raises(DataFormatError, match="fuse-every must be >= 1"):
        evaluate_fused(settings(seq, tiny_models, tmp_path / "o"), fuse_every=0, progress=False)

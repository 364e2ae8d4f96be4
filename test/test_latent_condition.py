"""The scan condition of stage 2: cell channels, their gathering per graph node, the conditional U-Net and its use
by the pipeline."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from olsd_ros.latent.condition import cell_condition, class_shares, node_condition, num_channels
from olsd_ros.latent.graphs import LATENT_DEPTH, latent_graphs
from olsd_ros.latent.unet import LatentUNet
from olsd_ros.options import SamplingOptions
from olsd_ros.spec import get_spec
from olsd_ros.structure.condition import FEATURES
from olsd_ros.taxonomy import IGNORE

SPEC = get_spec("kitti")


def test_class_shares_count_labeled_hits_per_cell():
    hits = np.zeros(SPEC.grid, dtype=np.uint8)
    hits[0, 0, 0], hits[1, 2, 1], hits[7, 7, 0] = 9, 9, 1  # cell (0, 0, 0): two road voxels, one car
    hits[3, 3, 0] = IGNORE  # a hit without a label does not count
    hits[8, 0, 0] = 15  # cell (1, 0, 0): vegetation only
    shares = class_shares(hits, SPEC)
    assert shares.shape == (SPEC.num_classes - 1, *SPEC.coarse)
    assert shares[9 - 1, 0, 0, 0] == pytest.approx(2 / 3) and shares[1 - 1, 0, 0, 0] == pytest.approx(1 / 3)
    assert shares[15 - 1, 1, 0, 0] == 1.0
    assert shares[:, 0, 0, 0].sum() == pytest.approx(1.0)
    assert shares[:, 2:].sum() == 0.0  # cells without labeled hits are all zero


def test_cell_condition_stacks_scan_features_and_shares():
    feats = np.random.default_rng(0).random((len(FEATURES), *SPEC.coarse), dtype=np.float32)
    cells = cell_condition(feats, None, SPEC)
    assert cells.shape == (num_channels(SPEC.num_classes), *SPEC.coarse)
    np.testing.assert_array_equal(cells[: len(FEATURES)], feats)
    assert not cells[len(FEATURES):].any()


def test_node_condition_matches_cells_and_pooled_leaves():
    rng = np.random.default_rng(1)
    split = torch.zeros(2, *SPEC.coarse, dtype=torch.bool)
    split[0, :8, :8, :4] = torch.from_numpy(rng.random((8, 8, 4)) < 0.5)
    split[1, 16:, 8:20, 2:10] = True
    graphs = latent_graphs(split)
    cells = torch.from_numpy(rng.standard_normal((2, 5, *SPEC.coarse)).astype(np.float32))
    cond = node_condition(graphs, cells)
    g, octree = graphs.graphs[LATENT_DEPTH], graphs.octree
    assert cond.shape == (g.num_nodes, 5)
    cube = torch.zeros(2, 5, 32, 32, 32)
    cube[..., :16] = cells
    for row in range(0, g.num_nodes, 7):
        e, i = int(g.node_depth[row]), int(g.node_index[row])
        b, (x, y, z) = int(octree.batch[e][i]), (int(v) for v in octree.coord[e][i])
        s = 1 << (LATENT_DEPTH - e)
        want = cube[b, :, x * s:(x + 1) * s, y * s:(y + 1) * s, z * s:(z + 1) * s].mean(dim=(1, 2, 3))
        torch.testing.assert_close(cond[row], want)
    pooled = F.avg_pool3d(cube, 4)  # the depth-3 leaves against a dense pooling
    rows = torch.nonzero(g.node_depth == 3).squeeze(1)
    c = octree.coord[3][g.node_index[rows]]
    torch.testing.assert_close(cond[rows], pooled[octree.batch[3][g.node_index[rows]], :, c[:, 0], c[:, 1], c[:, 2]])


def test_conditional_unet_starts_as_the_unconditional_one_and_then_uses_the_condition():
    torch.manual_seed(0)
    split = torch.zeros(1, *SPEC.coarse, dtype=torch.bool)
    split[0, 4:12, 4:12, :3] = True
    graphs = latent_graphs(split)
    n = graphs.graphs[LATENT_DEPTH].num_nodes
    plain, cond_net = LatentUNet(4, (8, 16), groups=4), LatentUNet(4, (8, 16), groups=4, cond_channels=3)
    missing = cond_net.load_state_dict(plain.state_dict(), strict=False).missing_keys
    assert missing and all(k.startswith("cond_in.") for k in missing)
    for p in (plain.conv_out.weight, cond_net.conv_out.weight):  # a non-zero output layer, the same in both
        torch.nn.init.normal_(p, generator=torch.Generator().manual_seed(3))
    x, t, cond = torch.randn(n, 4), torch.tensor([500]), torch.randn(n, 3)
    torch.testing.assert_close(cond_net(x, t, graphs, cond), plain(x, t, graphs))  # zero-initialised branch
    torch.nn.init.normal_(cond_net.cond_in[2].weight)
    assert not torch.allclose(cond_net(x, t, graphs, cond), cond_net(x, t, graphs, None))
    with pytest.raises(ValueError, match="condition"):
        cond_net(x, t, graphs, torch.randn(n, 2))


def test_pipeline_stage2_takes_the_scan_condition(tiny_models):
    from toy_scenes import toy_grid, toy_scan

    from olsd_ros.pipeline import CompletionPipeline

    pipe = CompletionPipeline.from_pretrained(tiny_models, "cpu")
    assert pipe.latent.conditional and pipe.latent.config.cond_channels == num_channels(SPEC.num_classes)
    assert pipe.latent_conditioning("auto") == "learned" and pipe.latent_conditioning("blend") == "blend"
    rng = np.random.default_rng(0)
    points = toy_scan(toy_grid(rng), rng)
    seen = []
    original = pipe.latent.unet.forward
    pipe.latent.unet.forward = lambda x, t, graphs, cond=None: (seen.append(cond), original(x, t, graphs, cond))[1]
    pipe.complete(points, None, SamplingOptions(conditioning="auto"))
    assert seen and all(c is not None and c.abs().sum() > 0 for c in seen)
    seen.clear()
    pipe.complete(points, None, SamplingOptions(conditioning="blend"))
    assert seen and all(c is None for c in seen)


def test_condition_cache_is_carved_with_its_margin(tiny_models, tmp_path):
    from safetensors import safe_open
    from safetensors.torch import load_file

    from olsd_ros.config import ConfigError
    from olsd_ros.data import semantickitti as sk
    from olsd_ros.grid import voxelize as vz
    from olsd_ros.latent.condition import scan_condition
    from olsd_ros.latent.dataset import build_condition_cache
    from olsd_ros.latent.task import LatentTask
    from olsd_ros.segment.model import Segmenter
    from olsd_ros.train.config import TrainConfig

    root, out = tiny_models.parent / "data", tmp_path / "cells"
    build_condition_cache(root, ["01"], out, SPEC, tiny_models / "segment", progress=False)
    first = sorted(out.rglob("*.safetensors"))[0]
    stamp = first.stat().st_mtime_ns
    build_condition_cache(root, ["01"], out, SPEC, tiny_models / "segment", progress=False, margin="voxel")
    assert first.stat().st_mtime_ns == stamp  # made with the same segmenter and margin: kept
    build_condition_cache(root, ["01"], out, SPEC, tiny_models / "segment", progress=False, margin="grazing")
    with safe_open(str(first), "pt") as f:
        assert f.metadata()["carving_margin"] == "grazing"
    scan = root / "sequences" / "01" / "velodyne" / f"{first.stem}.bin"
    points = sk.read_scan(scan)[:, :3]
    points = points[np.isfinite(points).all(1) & (np.linalg.norm(points, axis=1) <= 80.0)]
    labels = Segmenter.from_pretrained(tiny_models / "segment", "cpu").label_hits(vz.occupancy(points, SPEC))
    expected = torch.from_numpy(scan_condition(points, labels, SPEC, 80.0, margin="grazing")).half()
    assert torch.equal(load_file(str(first))["cells"], expected)

    cfg = TrainConfig(stage="latent", data={"cache": str(tmp_path / "c"), "carving_margin": "wide",
                                             "train_sequences": ["00"], "val_sequences": ["01"]})
    with pytest.raises(ConfigError, match="carving_margin 'wide' is not one of voxel, grazing"):
        LatentTask(cfg)

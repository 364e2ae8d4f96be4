"""Latent diffusion: cache row alignment, batching, the graph U-Net, training through the CLI, known latents."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from safetensors.torch import load_file
from toy_scenes import write_toy_sequences

from olsd_ros.checkpoint import load_model, save_model
from olsd_ros.cli.main import main
from olsd_ros.cli.train import TASKS
from olsd_ros.data.ssc_dataset import SemanticGridDataset
from olsd_ros.diffusion import RePaint
from olsd_ros.grid.carving import FREE, OCCUPIED, UNKNOWN
from olsd_ros.latent import (
    CacheError,
    LatentCacheDataset,
    LatentModel,
    LatentUNet,
    build_latent_cache,
    canonical_order,
    collate_latents,
    known_latents,
    latent_graphs,
    place_scenes,
    read_index,
    split_scenes,
)
from olsd_ros.latent.graphs import find_rows, node_keys
from olsd_ros.octree import Octree, dual_graph, occupancy_pyramid
from olsd_ros.spec import KITTI
from olsd_ros.structure.dataset import split_signal
from olsd_ros.vae.pretrained import load_vae

TINY_LATENT = Path(__file__).resolve().parents[1] / "olsd_ros" / "configs" / "latent_tiny.yaml"
TINY_VAE = {"channels": [8, 16], "latent_dim": 4, "resblocks": 1, "groups": 4, "patch_embed": 8, "patch_hidden": 8}


@pytest.fixture(scope="module")
def world(tmp_path_factory) -> dict:
    """Toy sequences 00 (4 frames) and 01 (2), a VAE trained 3 steps on them, and its latent cache."""
    tmp = tmp_path_factory.mktemp("latent")
    data = write_toy_sequences(tmp / "data", {"00": 4, "01": 2})
    cfg = {"stage": "vae", "spec": "kitti", "seed": 0, "device": "cpu", "out": str(tmp / "vae"),
           "data": {"root": str(data), "train_sequences": ["00"], "val_sequences": ["01"]},
           "model": {**TINY_VAE, "depth_stop": 5},
           "train": {"steps": 3, "batch_size": 2, "lr": 0.01, "warmup_steps": 1, "num_workers": 0,
                     "eval_every": 3, "ckpt_every": 3, "log_every": 3, "eval_batches": 1}}
    (tmp / "vae.yaml").write_text(yaml.safe_dump(cfg))
    assert main(["train", "vae", "--config", str(tmp / "vae.yaml"), "--no-progress"]) == 0
    vae_dir = tmp / "vae" / "model"
    build_latent_cache(vae_dir, data, ["00", "01"], tmp / "cache", progress=False)
    grids = SemanticGridDataset(data, ["00", "01"], KITTI, augment=False)
    return {"tmp": tmp, "data": data, "vae_dir": vae_dir, "vae": load_vae(vae_dir), "cache": tmp / "cache",
            "grids": [grids[i] for i in range(len(grids))]}


def randomized(module: torch.nn.Module, seed: int, scale: float = 0.1) -> torch.nn.Module:
    """The module with all parameters redrawn (so zero-initialised outputs respond)."""
    params = list(module.parameters())
    torch.nn.utils.vector_to_parameters(scale * torch.randn(sum(p.numel() for p in params),
                                                            generator=torch.Generator().manual_seed(seed)), params)
    return module


def test_vae_latent_rows_align_with_the_structure_graph(world):
    grid = world["grids"][0]
    posterior, graphs = world["vae"].encode(grid[None])
    g_vae = graphs.graphs[5]
    octree = Octree.from_occupancy(split_signal(grid, KITTI), depth=5, full_depth=3)  # what stage 1 produces
    g_struct = dual_graph(octree, 5)
    assert posterior.mean.shape[0] == g_vae.num_nodes == g_struct.num_nodes
    assert torch.equal(g_vae.node_depth, g_struct.node_depth) and torch.equal(g_vae.edge_index, g_struct.edge_index)
    assert torch.equal(g_vae.edge_type, g_struct.edge_type)
    keys_vae = torch.cat([graphs.octree.key[d][g_vae.node_index[g_vae.node_depth == d]] for d in (3, 4, 5)])
    keys_struct = torch.cat([octree.key[d][g_struct.node_index[g_struct.node_depth == d]] for d in (3, 4, 5)])
    assert torch.equal(keys_vae, keys_struct)
    assert torch.equal(canonical_order(graphs), torch.arange(g_vae.num_nodes))  # one scene: canonical = graph order
    cached = load_file(str(world["cache"] / "00" / "000000.safetensors"))
    assert torch.equal(cached["split"], split_signal(grid, KITTI))
    assert torch.equal(cached["latent"], posterior.mean)


def test_cache_index_resume_and_foreign_vae(world):
    index = read_index(world["cache"])
    assert [f["sequence"] for f in index["frames"]] == ["00"] * 4 + ["01"] * 2
    z = torch.cat([load_file(str(p))["latent"] for p in sorted(world["cache"].glob("*/*.safetensors"))]).double()
    assert np.allclose(index["stats"]["mean"], z.mean(0).numpy(), atol=1e-5)
    assert index["stats"]["std"] == pytest.approx(float((z - z.mean(0)).square().mean().sqrt()), rel=1e-5)
    first = world["cache"] / "00" / "000000.safetensors"
    stamp = first.stat().st_mtime_ns
    build_latent_cache(world["vae_dir"], world["data"], ["00"], world["cache"], progress=False)
    assert first.stat().st_mtime_ns == stamp  # resumed: nothing re-encoded
    other = world["tmp"] / "vae_other"
    config, state = load_model(world["vae_dir"], "vae")
    save_model(other, {k: v + 1e-3 if v.is_floating_point() else v for k, v in state.items()},
               {k: v for k, v in config.items() if k not in ("weights", "format_version")})
    with pytest.raises(CacheError, match="another cache directory"):
        build_latent_cache(other, world["data"], ["00"], world["cache"], progress=False)
    with pytest.raises(CacheError, match="expected"):
        LatentCacheDataset(world["cache"], ["00"], vae_sha256="0" * 64)


def test_collate_places_each_scene_at_its_rows(world):
    ds = LatentCacheDataset(world["cache"], ["00", "01"])
    items = [ds[i] for i in (3, 0, 5)]
    mean, std = torch.tensor([0.5, -1.0, 0.0, 2.0]), 3.0
    batch = collate_latents(items, mean, std)
    g = batch.graphs.graphs[5]
    for b, item in enumerate(items):
        single = latent_graphs(item["split"])
        rows = find_rows(batch.graphs, single.graphs[5].node_depth, torch.full_like(single.graphs[5].batch, b),
                         node_keys(single))
        assert (rows >= 0).all() and torch.equal(g.batch[rows], torch.full_like(rows, b))
        assert torch.equal(batch.x0[rows], (item["latent"] - mean) / std)
    assert int((g.batch == 0).sum()) == items[0]["latent"].shape[0]
    assert all(torch.equal(a, b) for a, b in zip(split_scenes(batch.graphs, batch.x0),
                                                 [(it["latent"] - mean) / std for it in items], strict=True))
    # the batched VAE encodes the same latents, at the same batched rows, as the per-scene cache
    grids = torch.stack([world["grids"][i] for i in (3, 0, 5)])
    with torch.no_grad():
        posterior, _ = world["vae"].encode(grids)
    placed = place_scenes(batch.graphs, [it["latent"] for it in items])
    assert torch.allclose(posterior.mean, placed, atol=1e-4)


def test_unet_shape_timestep_and_scene_independence(world):
    ds = LatentCacheDataset(world["cache"], ["00", "01"])
    items = [ds[i] for i in (1, 4, 2)]
    unet = LatentUNet(4, (8, 16, 16), groups=4)
    batch = collate_latents(items, torch.zeros(4), 1.0)
    t = torch.tensor([10, 500, 900])
    assert torch.equal(unet(batch.x0, t, batch.graphs), torch.zeros_like(batch.x0))  # zero-initialised output
    randomized(unet, 0)
    out = unet(batch.x0, t, batch.graphs)
    assert out.shape == batch.x0.shape and torch.isfinite(out).all()
    assert not torch.allclose(out, unet(batch.x0, torch.tensor([10, 500, 901]), batch.graphs))
    moved = unet(batch.x0, torch.tensor([10, 500, 901]), batch.graphs)
    scenes, scenes_moved = split_scenes(batch.graphs, out), split_scenes(batch.graphs, moved)
    assert torch.equal(scenes[0], scenes_moved[0]) and not torch.allclose(scenes[2], scenes_moved[2])
    perm = [2, 0, 1]
    permuted = collate_latents([items[i] for i in perm], torch.zeros(4), 1.0)
    out_p = split_scenes(permuted.graphs, unet(permuted.x0, t[perm], permuted.graphs))
    for j, i in enumerate(perm):
        assert torch.allclose(out_p[j], scenes[i], atol=1e-5)


def test_known_latents_mark_observed_nodes(world):
    full = world["grids"][1]
    partial = full.clone()
    partial[:, 132:] = 0  # the scan saw y < 132 only
    partial[16:32, 96:112, :] = 255  # cells holding unlabeled hits only hold no patches: not known
    graphs = latent_graphs(split_signal(full, KITTI))  # completed structure: the full scene
    x_ref, mask = known_latents(world["vae"], partial[None], graphs)
    g = graphs.graphs[5]
    cell_in = split_signal(partial, KITTI)
    assert split_signal(full, KITTI)[2:4, 12:14].any() and not cell_in[2:4, 12:14].any()
    at5 = g.node_depth == 5
    coord5 = graphs.octree.coord[5][g.node_index[at5]]
    expected = torch.zeros(g.num_nodes, dtype=torch.bool)
    expected[at5] = cell_in[coord5[:, 0], coord5[:, 1], coord5[:, 2].clamp(max=15)] & (coord5[:, 2] < 16)
    assert mask.shape == (g.num_nodes, 1) and torch.equal(mask[:, 0] > 0, expected) and expected.any()
    assert (x_ref[~expected] == 0).all()
    posterior, in_graphs = world["vae"].encode(partial[None])
    in_g = in_graphs.graphs[5]
    lookup = {(int(d), int(k)): r for r, (d, k) in enumerate(zip(in_g.node_depth, node_keys(in_graphs), strict=True))}
    keys = node_keys(graphs)
    for r in torch.nonzero(expected).squeeze(1)[:20].tolist():
        assert torch.equal(x_ref[r], posterior.mean[lookup[(5, int(keys[r]))]])

    seen = torch.zeros(1, 32, 32, 16)
    seen[0, :4] = 0.9  # the scan saw 90% of the voxels of cells x < 4, 10% elsewhere
    seen[0, 4:] = 0.1
    _, mask_seen = known_latents(world["vae"], partial[None], graphs, seen=seen, min_seen=0.5)
    assert torch.equal(mask_seen[:, 0] > 0, expected & (torch.zeros(g.num_nodes, dtype=torch.bool).index_put(
        (torch.nonzero(at5).squeeze(1),), coord5[:, 0] < 4)))
    assert (mask_seen > 0).sum() < (mask > 0).sum()
    _, mask_all = known_latents(world["vae"], partial[None], graphs, seen=seen, min_seen=0.0)
    assert torch.equal(mask_all, mask)

    state = torch.full((32, 32, 16), UNKNOWN, dtype=torch.uint8)
    state[:, :16] = FREE  # carved free space at y < 16 coarse cells ...
    state[cell_in] = OCCUPIED  # ... except where hits are
    _, mask_tri = known_latents(world["vae"], partial[None], graphs, state[None])
    free = torch.ones(1, 32, 32, 32, dtype=torch.bool)
    free[0, :, :, :16] = state == FREE
    free_pyr = [~p for p in occupancy_pyramid(~free, 5)]
    occ_pyr = occupancy_pyramid(cell_in, 5)
    leaf_expected = torch.zeros_like(expected)
    for e in (3, 4):
        rows = torch.nonzero(g.node_depth == e).squeeze(1)
        c = graphs.octree.coord[e][g.node_index[rows]]
        exists_in_input = torch.ones_like(rows, dtype=torch.bool) if e == 3 else occ_pyr[e - 1][0, c[:, 0] // 2,
                                                                                                c[:, 1] // 2,
                                                                                                c[:, 2] // 2]
        leaf_expected[rows] = free_pyr[e][0, c[:, 0], c[:, 1], c[:, 2]] & exists_in_input
    assert leaf_expected.any() and not leaf_expected.all()
    assert torch.equal(mask_tri[:, 0] > 0, expected | leaf_expected)


def latent_config(world, tmp_path: Path) -> Path:
    cfg = yaml.safe_load(TINY_LATENT.read_text())
    cfg["out"] = str(tmp_path / "run")
    cfg["data"] = {"vae": str(world["vae_dir"]), "root": str(world["data"]), "cache": str(tmp_path / "cache"),
                   "train_sequences": ["00"], "val_sequences": ["01"]}
    path = tmp_path / "latent.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_train_export_reload_generate_and_complete(world, tmp_path, monkeypatch):
    monkeypatch.setitem(TASKS, "latent", "olsd_ros.latent.task:LatentTask")
    assert main(["train", "latent", "--config", str(latent_config(world, tmp_path)), "--no-progress"]) == 0
    records = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    evals = [r for r in records if "val/mse_t100" in r]
    assert [r["step"] for r in evals] == [4, 8] and all(np.isfinite(r["val/sample_std"]) for r in evals)
    assert read_index(tmp_path / "cache")["frames"][0]["sequence"] == "00"  # the cache was built first

    model = LatentModel.from_pretrained(tmp_path / "run" / "model", "cpu", "kitti")
    assert model.config.channels == (8, 16) and model.config.latent_dim == 4
    model.check_vae(world["vae_dir"])
    index = read_index(tmp_path / "cache")
    assert model.scale.std == pytest.approx(index["stats"]["std"])
    randomized(model.unet, 1, 0.05)  # 8 steps leave the output layer near zero; make the sampler's path visible

    full, partial = world["grids"][4], world["grids"][4].clone()
    partial[:, 132:] = 0
    graphs = latent_graphs(split_signal(full, KITTI)[None])
    z = model.generate(graphs, steps=3, generator=torch.Generator().manual_seed(0))
    assert z.shape == (graphs.graphs[5].num_nodes, 4) and torch.isfinite(z).all()
    assert torch.equal(z, model.generate(graphs, steps=3, generator=torch.Generator().manual_seed(0)))
    assert not torch.equal(z, model.generate(graphs, steps=3, generator=torch.Generator().manual_seed(1)))

    x_ref, mask = known_latents(world["vae"], partial[None], graphs)
    known = mask[:, 0] > 0
    assert known.any() and not known.all()
    for repaint in (None, RePaint(1, 2)):
        done = model.complete(graphs, x_ref, mask, steps=3, repaint=repaint,
                              generator=torch.Generator().manual_seed(2))
        assert torch.equal(done[known], x_ref[known])  # exactly, bit for bit
        assert not torch.allclose(done[~known], x_ref[~known])
    shutil.rmtree(tmp_path / "cache")

"""Graph layers and patch encoder/decoder of olsd_ros.nn against slow references and invariants."""

import math

import pytest
import torch
import torch.nn.functional as F

from olsd_ros.nn import (
    GraphConv,
    GraphDownsample,
    GraphGroupNorm,
    GraphPool,
    GraphResample,
    GraphResBlock,
    GraphUnpool,
    GraphUpsample,
    PatchDecoder,
    PatchEncoder,
    TimestepResBlock,
    extract_patches,
    scatter_patches,
    timestep_embedding,
)

DEVICES = ["cpu", pytest.param("cuda", marks=pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA"))]


def random_graph(n: int = 60, b: int = 2, extra: int = 4, num_node_types: int = 4, seed: int = 0):
    """A graph of b scenes: a self loop per node plus `extra` * n random typed edges inside each scene."""
    g = torch.Generator().manual_seed(seed)
    batch = torch.sort(torch.randint(0, b, (n,), generator=g)).values
    src = torch.randint(0, n, (extra * n,), generator=g)
    dst = torch.randint(0, n, (extra * n,), generator=g)
    same = batch[src] == batch[dst]
    src, dst = src[same], dst[same]
    loops = torch.arange(n)
    edge_index = torch.stack([torch.cat([src, loops]), torch.cat([dst, loops])])
    edge_type = torch.cat([torch.randint(0, 6, (src.shape[0],), generator=g), torch.full((n,), 6)])
    node_type = torch.randint(0, num_node_types, (n,), generator=g)
    return edge_index, edge_type, node_type, batch


def slow_graph_conv(conv: GraphConv, x, edge_index, edge_type, node_type):
    """Loop over nodes and edge types: the mean of [x_j, onehot(type_j)] per type, concatenated, times the weight."""
    h = torch.cat([x, F.one_hot(node_type, conv.num_node_types).to(x.dtype)], dim=1)
    edges = list(zip(*edge_index.tolist(), edge_type.tolist(), strict=True))
    rows = []
    for i in range(x.shape[0]):
        parts = []
        for t in range(conv.num_edge_types):
            srcs = [j for j, d, e in edges if d == i and e == t]
            parts.append(h[srcs].mean(0) if srcs else h.new_zeros(h.shape[1]))
        rows.append(torch.cat(parts) @ conv.weight)
    return torch.stack(rows)


@pytest.mark.parametrize("device", DEVICES)
def test_graph_conv_matches_slow_reference(device):
    torch.manual_seed(0)
    edge_index, edge_type, node_type, _ = random_graph()
    x = torch.randn(60, 5, dtype=torch.float64)
    conv = GraphConv(5, 3, num_node_types=4).double()
    ref = slow_graph_conv(conv, x, edge_index, edge_type, node_type)
    conv = conv.to(device)
    out = conv(x.to(device), edge_index.to(device), edge_type.to(device), node_type.to(device))
    assert conv.weight.shape == (7 * (5 + 4), 3)
    torch.testing.assert_close(out.cpu(), ref)


def test_graph_conv_permutation_equivariant():
    torch.manual_seed(1)
    edge_index, edge_type, node_type, _ = random_graph(n=80, seed=1)
    x = torch.randn(80, 8, dtype=torch.float64)
    conv = GraphConv(8, 6).double()
    perm = torch.randperm(80)
    inverse = torch.empty_like(perm)
    inverse[perm] = torch.arange(80)
    edge_perm = torch.randperm(edge_type.shape[0])
    out = conv(x, edge_index, edge_type, node_type)
    out_p = conv(x[perm], inverse[edge_index][:, edge_perm], edge_type[edge_perm], node_type[perm])
    torch.testing.assert_close(out_p, out[perm])


def test_graph_conv_types_matter():
    torch.manual_seed(2)
    edge_index, edge_type, node_type, _ = random_graph(seed=2)
    x = torch.randn(60, 4)
    conv = GraphConv(4, 4)
    out = conv(x, edge_index, edge_type, node_type)
    assert not torch.allclose(out, conv(x, edge_index, (edge_type + 1) % 7, node_type))
    assert not torch.allclose(out, conv(x, edge_index, edge_type, (node_type + 1) % 4))


def test_group_norm_single_scene_matches_torch():
    torch.manual_seed(3)
    x = torch.randn(50, 12, dtype=torch.float64) * 3 + 1
    norm = GraphGroupNorm(12, 4).double()
    with torch.no_grad():
        norm.weight.uniform_(0.5, 2)
        norm.bias.normal_()
    ref = F.group_norm(x.T[None], 4, norm.weight, norm.bias, norm.eps)[0].T
    torch.testing.assert_close(norm(x, torch.zeros(50, dtype=torch.long)), ref)


def test_group_norm_per_scene_stats_and_independence():
    torch.manual_seed(4)
    batch = torch.cat([torch.zeros(40, dtype=torch.long), torch.ones(70, dtype=torch.long)])
    x = torch.randn(110, 16) * torch.where(batch[:, None] == 0, 5.0, 0.2) + torch.where(batch[:, None] == 0, 3.0, -7.0)
    norm = GraphGroupNorm(16, 4)
    out = norm(x, batch)
    for s in (0, 1):
        per_group = out[batch == s].view(-1, 4, 4).transpose(0, 1).reshape(4, -1)
        torch.testing.assert_close(per_group.mean(1), torch.zeros(4), atol=1e-5, rtol=0)
        torch.testing.assert_close(per_group.var(1, unbiased=False), torch.ones(4), atol=1e-3, rtol=0)
    x2 = x.clone()
    x2[batch == 1] = torch.randn(70, 16) * 100
    out2 = norm(x2, batch)
    torch.testing.assert_close(out2[batch == 0], out[batch == 0])
    assert not torch.allclose(out2[batch == 1], out[batch == 1])
    torch.testing.assert_close(norm(x, batch, num_scenes=3), out)


def test_group_norm_rejects_bad_groups():
    with pytest.raises(ValueError):
        GraphGroupNorm(10, 4)


def random_resample(k: int = 7, m: int = 5, seed: int = 0) -> GraphResample:
    """A coarse graph of k leaves + m parents and a fine graph of k leaves + 8m children, rows shuffled."""
    g = torch.Generator().manual_seed(seed)
    fine = torch.randperm(k + 8 * m, generator=g)
    coarse = torch.randperm(k + m, generator=g)
    return GraphResample(fine[:k], coarse[:k], fine[k:].view(m, 8), coarse[k:], k + 8 * m, k + m)


def test_resample_validate_and_contiguous():
    r = random_resample()
    r.validate()
    with pytest.raises(ValueError):
        GraphResample(r.keep_fine, r.keep_coarse, r.child_rows, r.parent_rows, r.num_fine + 1, r.num_coarse)
    bad = r.child_rows.clone()
    bad[0, 0] = bad[0, 1]
    with pytest.raises(ValueError):
        GraphResample(r.keep_fine, r.keep_coarse, bad, r.parent_rows, r.num_fine, r.num_coarse).validate()
    c = GraphResample.contiguous(torch.tensor([3, 0]), torch.tensor([1, 2]), 4)
    c.validate()
    assert c.child_rows[1].tolist() == list(range(10, 18)) and c.keep_fine.tolist() == [0, 1]


def test_down_upsample_shapes_and_values():
    torch.manual_seed(5)
    r = random_resample()
    x = torch.randn(r.num_fine, 6)
    down = GraphDownsample(6, 10)
    y = down(x, r)
    assert y.shape == (r.num_coarse, 10)
    torch.testing.assert_close(y[r.parent_rows[2]], down.children_linear(x[r.child_rows[2]].flatten()))
    torch.testing.assert_close(y[r.keep_coarse[1]], down.leaf_linear(x[r.keep_fine[1]]))
    up = GraphUpsample(10, 4)
    z = up(y, r)
    assert z.shape == (r.num_fine, 4)
    torch.testing.assert_close(z[r.child_rows[3, 5]], up.children_linear(y[r.parent_rows[3]]).view(8, 4)[5])
    torch.testing.assert_close(z[r.keep_fine[0]], up.leaf_linear(y[r.keep_coarse[0]]))


def test_pool_unpool():
    torch.manual_seed(6)
    r = random_resample(seed=6)
    const = torch.full((r.num_fine, 3), 2.5)
    pooled = GraphPool()(const, r)
    assert pooled.shape == (r.num_coarse, 3)
    torch.testing.assert_close(GraphUnpool()(pooled, r), const)
    xc = torch.randn(r.num_coarse, 3)
    torch.testing.assert_close(GraphPool()(GraphUnpool()(xc, r), r), xc)
    xf = torch.randn(r.num_fine, 3)
    torch.testing.assert_close(GraphPool()(xf, r)[r.parent_rows[0]], xf[r.child_rows[0]].mean(0))


def test_timestep_embedding():
    emb = timestep_embedding(torch.tensor([0, 1, 500]), 9)
    assert emb.shape == (3, 9)
    torch.testing.assert_close(emb[0], torch.tensor([1.0] * 4 + [0.0] * 5))
    assert (emb[:, 8] == 0).all()
    assert torch.allclose(emb[1, :4], torch.cos(torch.exp(-math.log(1e4) * torch.arange(4) / 4)))
    assert (emb[1] - emb[2]).abs().max() > 0.1


@pytest.mark.parametrize("device", DEVICES)
def test_blocks_forward_backward(device):
    torch.manual_seed(7)
    edge_index, edge_type, node_type, batch = (t.to(device) for t in random_graph(n=64, seed=7))
    x = torch.randn(64, 8, device=device, requires_grad=True)
    block = GraphResBlock(8, 16, groups=4, dropout=0.1).to(device)
    out = block(x, edge_index, edge_type, node_type, batch)
    out.square().mean().backward()
    assert out.shape == (64, 16) and torch.isfinite(x.grad).all() and x.grad.abs().sum() > 0
    for name, p in block.named_parameters():
        assert p.grad is not None and torch.isfinite(p.grad).all() and p.grad.abs().sum() > 0, name

    tblock = TimestepResBlock(16, 16, emb_dim=12, groups=8).to(device)
    emb = timestep_embedding(torch.tensor([3, 700], device=device), 12)
    h = out.detach().requires_grad_()
    y = tblock(h, emb, edge_index, edge_type, node_type, batch)
    torch.testing.assert_close(y, h)  # zero-initialised last conv: the block starts as its skip
    with torch.no_grad():
        tblock.conv2.weight.normal_(0, 0.1)
    y = tblock(h, emb, edge_index, edge_type, node_type, batch)
    y.square().mean().backward()
    for name, p in tblock.named_parameters():
        assert p.grad is not None and torch.isfinite(p.grad).all() and p.grad.abs().sum() > 0, name
    y_other = tblock(h, emb.flip(0), edge_index, edge_type, node_type, batch)
    assert not torch.allclose(y, y_other)


def test_resample_modules_backward():
    torch.manual_seed(8)
    r = random_resample(seed=8)
    x = torch.randn(r.num_fine, 4, requires_grad=True)
    y = GraphUpsample(8, 4)(GraphDownsample(4, 8)(x, r), r)
    y.sum().backward()
    assert torch.isfinite(x.grad).all() and (x.grad != 0).all()


def block_at(grid: torch.Tensor, patch, b: int, i: int, j: int, k: int) -> torch.Tensor:
    """The voxels of patch (i, j, k) of scene b, by slicing."""
    (px, py, pz) = patch
    return grid[b, i * px:(i + 1) * px, j * py:(j + 1) * py, k * pz:(k + 1) * pz]


def random_label_grid(shape, patch, seed: int, empty_frac: float = 0.7) -> torch.Tensor:
    """Random class ids (some 255) with about empty_frac of the patches all zero."""
    g = torch.Generator().manual_seed(seed)
    grid = torch.randint(0, 20, shape, generator=g)
    grid[torch.rand(shape, generator=g) < 0.05] = 255
    b, x, y, z = shape
    keep = torch.rand(b, x // patch[0], y // patch[1], z // patch[2], generator=g) > empty_frac
    keep = keep.repeat_interleave(patch[0], 1).repeat_interleave(patch[1], 2).repeat_interleave(patch[2], 3)
    return grid * keep


@pytest.mark.parametrize("patch", [(4, 4, 1), (2, 2, 1), (2, 2, 2)])
def test_extract_scatter_round_trip(patch):
    shape = (2, 16, 8, 4)
    grid = random_label_grid(shape, patch, seed=9)
    grid[0, : patch[0], : patch[1], : patch[2]] = 255  # an ignore-only patch counts as empty
    patches, coords, nonempty = extract_patches(grid, patch)
    assert patches.shape == (coords.shape[0], *patch) and patches.dtype == grid.dtype
    assert nonempty.shape == (2, 16 // patch[0], 8 // patch[1], 4 // patch[2]) and not nonempty[0, 0, 0, 0]
    for b, i, j, k in [(0, 0, 0, 0), (1, 1, 1, 1), (1, 2, 0, 1)]:
        block = block_at(grid, patch, b, i, j, k)
        assert bool(nonempty[b, i, j, k]) == bool(((block != 0) & (block != 255)).any())
    assert 0 < nonempty.float().mean() < 0.6
    back = scatter_patches(patches, coords, shape)
    expected = grid.clone()
    expected[0, : patch[0], : patch[1], : patch[2]] = 0
    assert torch.equal(back, expected)
    patches_all, coords_all, _ = extract_patches(grid, patch, ignore_index=None)
    assert torch.equal(scatter_patches(patches_all, coords_all, shape), grid)
    assert torch.equal(patches[3], block_at(grid, patch, *coords[3].tolist()))
    keys = coords @ torch.tensor([10**6, 10**4, 10**2, 1])
    assert (keys[1:] > keys[:-1]).all()  # row-major (b, i, j, k) order


@pytest.mark.parametrize("patch", [(4, 4, 1), (2, 2, 1), (2, 2, 2)])
@pytest.mark.parametrize("device", DEVICES)
def test_patch_encoder_decoder_shapes(patch, device):
    ids = torch.randint(0, 20, (7, *patch), device=device)
    ids[0, 0, 0, 0] = 255
    enc, dec = PatchEncoder(20, patch, out_c=8).to(device), PatchDecoder(8, 20, patch).to(device)
    z = enc(ids)
    assert z.shape == (7, 8)
    assert dec(z).shape == (7, 20, *patch)
    assert not torch.allclose(z[0], enc(torch.where(ids == 255, 0, ids))[0])  # ignore is not empty


def test_patch_autoencoder_overfits():
    torch.manual_seed(10)
    patch = (4, 4, 1)
    ids = torch.randint(0, 20, (32, *patch))
    enc, dec = PatchEncoder(20, patch, out_c=16), PatchDecoder(16, 20, patch)
    opt = torch.optim.Adam([*enc.parameters(), *dec.parameters()], lr=3e-3)
    for _ in range(300):
        loss = F.cross_entropy(dec(enc(ids)), ids, ignore_index=255)
        opt.zero_grad()
        loss.backward()
        opt.step()
    accuracy = (dec(enc(ids)).argmax(1) == ids).float().mean()
    assert accuracy > 0.95, float(accuracy)


@pytest.mark.parametrize("patch", [(4, 4, 1), (2, 2, 1), (2, 2, 2)])
def test_patch_decoder_matrices_equal_its_convs(patch):
    """The decoder runs its convs as dense per-patch matrices: the logits and the gradients of the convs."""
    torch.manual_seed(0)
    dec = PatchDecoder(8, 20, patch)
    z = torch.randn(11, 8)
    fast = dec(z)
    h = F.silu(dec.mlp(z)).view(11, dec.hidden, *patch)
    slow = dec.conv2(F.silu(dec.conv1(h)))
    assert fast.shape == slow.shape == (11, 20, *patch)
    assert torch.allclose(fast, slow, atol=1e-5)
    assert not torch.allclose(fast, torch.zeros_like(fast))
    target = torch.randn_like(slow)
    grads = [torch.autograd.grad((out * target).sum(), [dec.conv1.weight, dec.conv2.weight, dec.conv2.bias])
             for out in (fast, slow)]
    for g_fast, g_slow in zip(*grads, strict=True):
        assert torch.allclose(g_fast, g_slow, atol=1e-4)


@pytest.mark.parametrize("dilation", [1, 2])
@pytest.mark.parametrize("channels_last", [False, True])
def test_conv3d_gives_the_reference_conv_for_either_memory_format(dilation, channels_last):
    from olsd_ros.nn.conv3d import Conv3d

    torch.manual_seed(0)
    conv = Conv3d(4, 5, 3, padding=dilation, dilation=dilation)
    x = torch.randn(1, 4, 16, 12, 8)
    if channels_last:
        x = x.contiguous(memory_format=torch.channels_last_3d)
    x.requires_grad_()
    out = conv(x)
    ref = F.conv3d(x.detach(), conv.weight, conv.bias, padding=dilation, dilation=dilation)
    torch.testing.assert_close(out, ref, atol=1e-5, rtol=1e-5)
    assert out.is_contiguous(memory_format=torch.channels_last_3d) == channels_last  # the layout is kept
    grad = torch.randn_like(out)
    (out * grad).sum().backward()
    x_ref = x.detach().clone().requires_grad_()
    (F.conv3d(x_ref, conv.weight, conv.bias, padding=dilation, dilation=dilation) * grad).sum().backward()
    torch.testing.assert_close(x.grad, x_ref.grad, atol=1e-5, rtol=1e-5)

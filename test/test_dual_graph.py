"""Dual octree graph and graph down/upsampling, checked against brute-force dense face adjacency."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from olsd_ros.octree import SELF_EDGE, DualGraph, Octree, dual_graph, sampling_map


def random_octree(seed: int, batch: int, depth: int, full: int, p: float) -> Octree:
    """An octree grown with random splits (shapes no occupancy pooling would give, e.g. big leaves among small)."""
    g = torch.Generator().manual_seed(seed)
    o = Octree.root(batch, full)
    for d in range(depth):
        n = o.num_nodes(d)
        o = o.grow(torch.ones(n, dtype=torch.bool) if d < full else torch.rand(n, generator=g) < p)
    return o


def occupancy_octree(seed: int, batch: int, depth: int, full: int, density: float) -> Octree:
    g = torch.Generator().manual_seed(seed)
    n = 1 << depth
    return Octree.from_occupancy(torch.rand(batch, n, n, n // 2, generator=g) < density, depth, full)


def paint(o: Octree, g: DualGraph) -> tuple[np.ndarray, np.ndarray]:
    """Graph row ids int64 [B, n, n, n] at the graph's depth resolution, and how many nodes cover each cell."""
    n = 1 << g.depth
    ids = np.full((o.batch_size, n, n, n), -1, dtype=np.int64)
    cover = np.zeros(ids.shape, dtype=np.int64)
    depth, index, batch = g.node_depth.numpy(), g.node_index.numpy(), g.batch.numpy()
    for row in range(g.num_nodes):  # brute force on purpose
        s = 1 << (g.depth - depth[row])
        x, y, z = (o.coord[int(depth[row])][index[row]] * s).tolist()
        ids[batch[row], x : x + s, y : y + s, z : z + s] = row
        cover[batch[row], x : x + s, y : y + s, z : z + s] += 1
    return ids, cover


def brute_force_edges(ids: np.ndarray, node_depth: np.ndarray, cross_depth: bool) -> set[tuple[int, int, int]]:
    """(source, target, side of the target holding the source) for the different ids across every fine-grid face."""
    edges = set()
    for axis in range(3):
        a = np.take(ids, np.arange(ids.shape[axis + 1] - 1), axis=axis + 1).ravel()
        b = np.take(ids, np.arange(1, ids.shape[axis + 1]), axis=axis + 1).ravel()
        pairs = np.unique(np.stack([a, b], axis=1)[a != b], axis=0)
        for i, j in pairs.tolist():
            if cross_depth or node_depth[i] == node_depth[j]:
                edges.add((j, i, 2 * axis))  # j lies on the +axis side of i
                edges.add((i, j, 2 * axis + 1))
    return edges


def edge_set(g: DualGraph) -> set[tuple[int, int, int]]:
    src, dst = g.edge_index.tolist()
    return set(zip(src, dst, g.edge_type.tolist(), strict=True))


def check_graph(o: Octree, g: DualGraph, cross_depth: bool) -> None:
    ids, cover = paint(o, g)
    assert (cover == 1).all(), "graph cubes must tile every scene exactly once"
    edges = edge_set(g)
    assert len(edges) == g.num_edges, "duplicate edges"
    loops = {e for e in edges if e[2] == SELF_EDGE}
    assert loops == {(i, i, SELF_EDGE) for i in range(g.num_nodes)}
    assert edges - loops == brute_force_edges(ids, g.node_depth.numpy(), cross_depth)
    assert edges == {(j, i, t if t == SELF_EDGE else t ^ 1) for i, j, t in edges}, "not symmetric"
    assert torch.equal(g.batch[g.edge_index[0]], g.batch[g.edge_index[1]]), "edge across scenes"
    key = (g.edge_index[1] * 7 + g.edge_type) * g.num_nodes + g.edge_index[0]
    assert bool((key[1:] > key[:-1]).all()), "edges not sorted by (target, type, source)"


def check_row_order(o: Octree, g: DualGraph) -> None:
    assert bool((g.node_depth[1:] >= g.node_depth[:-1]).all())
    block = torch.arange(g.num_leaves, g.num_nodes)
    assert torch.equal(g.node_depth[block], torch.full_like(block, g.depth))
    assert torch.equal(g.node_index[block], torch.arange(o.num_nodes(g.depth)))
    for e in range(g.full_depth, g.depth):
        rows = g.node_index[g.node_depth == e]
        assert torch.equal(rows, torch.nonzero(o.child[e] < 0).squeeze(1)), f"leaves of depth {e}"
    assert torch.equal(g.node_type, g.node_depth - g.full_depth)


@pytest.mark.parametrize("cross_depth", [True, False])
@pytest.mark.parametrize("seed", [0, 1])
def test_graph_equals_dense_adjacency_occupancy(seed, cross_depth):
    o = occupancy_octree(seed, batch=2, depth=5, full=2, density=0.02)
    for depth in range(2, 6):
        g = dual_graph(o, depth, cross_depth=cross_depth)
        check_row_order(o, g)
        check_graph(o, g, cross_depth)


@settings(max_examples=25, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 2**31 - 1), batch=st.integers(1, 3), depth=st.integers(1, 4), full=st.integers(0, 2),
       p=st.floats(0.1, 0.9), cross_depth=st.booleans())
def test_graph_equals_dense_adjacency_random_splits(seed, batch, depth, full, p, cross_depth):
    full = min(full, depth)
    o = random_octree(seed, batch, depth, full, p)
    g = dual_graph(o, int(torch.randint(full, depth + 1, (1,), generator=torch.Generator().manual_seed(seed))),
                   cross_depth=cross_depth)
    check_row_order(o, g)
    check_graph(o, g, cross_depth)


def test_cross_depth_flag_drops_only_mixed_depth_edges():
    o = random_octree(7, batch=2, depth=4, full=1, p=0.5)
    full, same = dual_graph(o, 4), dual_graph(o, 4, cross_depth=False)
    mixed = full.node_depth[full.edge_index[0]] != full.node_depth[full.edge_index[1]]
    assert bool(mixed.any())
    depth = full.node_depth.tolist()
    assert {(i, j, t) for i, j, t in edge_set(full) if depth[i] == depth[j]} == edge_set(same)


def test_uniform_grid_degree():
    """A complete level is a regular grid: interior cells have 6 face neighbours plus a self loop."""
    o = Octree.root(1, 3)
    for _ in range(3):
        o = o.grow(torch.ones(o.num_nodes(o.depth), dtype=torch.bool))
    g = dual_graph(o, 3)
    assert g.num_nodes == 512 and g.num_edges == 512 + 6 * 8 * 8 * 7
    degree = torch.bincount(g.edge_index[0], minlength=512)
    c = o.coord[3]
    interior = ((c > 0) & (c < 7)).all(dim=1)
    assert bool((degree[interior] == 7).all())


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_sampling_maps_cover_and_pool(seed):
    o = random_octree(seed, batch=2, depth=4, full=1, p=0.4)
    for depth in range(2, 5):
        fine, coarse = dual_graph(o, depth), dual_graph(o, depth - 1)
        m = sampling_map(o, depth)
        assert m.parent.shape[0] == fine.num_nodes and m.num_coarse == coarse.num_nodes
        assert m.num_leaves == fine.num_leaves
        # the coarse node of every fine row is the coarse graph node whose cube contains it
        ids, _ = paint(o, DualGraph(depth, o.full_depth, fine.edge_index, fine.edge_type, coarse.node_depth,
                                    coarse.node_index, coarse.batch, coarse.num_leaves))
        s = 1 << (depth - fine.node_depth)
        corner = torch.stack([o.coord[int(e)][i] for e, i in zip(fine.node_depth, fine.node_index, strict=True)])
        corner = corner * s[:, None]
        assert torch.equal(torch.from_numpy(ids[fine.batch, corner[:, 0], corner[:, 1], corner[:, 2]]), m.parent)
        # leaves map 1:1 onto the same octree node
        lf = torch.arange(m.num_leaves)
        assert torch.equal(coarse.node_depth[m.leaf_coarse], fine.node_depth[lf])
        assert torch.equal(coarse.node_index[m.leaf_coarse], fine.node_index[lf])
        # fine rows: the leaves 1:1, then 8 consecutive children per split coarse node; both maps partition
        assert torch.equal(m.parent, torch.cat([m.leaf_coarse, m.split_coarse.repeat_interleave(8)]))
        assert torch.equal(torch.cat([m.leaf_coarse, m.split_coarse]).sort().values, torch.arange(coarse.num_nodes))
        assert torch.equal(coarse.node_depth[m.split_coarse], torch.full_like(m.split_coarse, depth - 1))
        assert bool((o.child[depth - 1][coarse.node_index[m.split_coarse]] >= 0).all())

def test_empty_scene_graph():
    o = Octree.from_occupancy(torch.zeros(2, 64, 64, 32, dtype=torch.bool))
    g = dual_graph(o, 6)
    assert g.num_nodes == 2 * 512 and g.num_leaves == 2 * 512
    assert g.num_edges == 2 * (512 + 6 * 64 * 7)
    m = sampling_map(o, 6)
    assert m.num_coarse == 1024 and m.split_coarse.numel() == 0


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")
def test_cuda_matches_cpu():
    o = occupancy_octree(3, batch=2, depth=6, full=3, density=0.01)
    a, b = dual_graph(o, 6), dual_graph(o.to("cuda"), 6)
    assert torch.equal(a.edge_index, b.edge_index.cpu()) and torch.equal(a.edge_type, b.edge_type.cpu())
    m = sampling_map(o.to("cuda"), 6)
    assert torch.equal(m.parent.cpu(), sampling_map(o, 6).parent)

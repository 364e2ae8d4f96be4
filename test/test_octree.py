"""Octree: Morton keys, build from occupancy, grow from splits, dense conversions; checked against numpy pooling."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from olsd_ros.octree import Octree, morton


def random_occupancy(seed: int, shape: tuple[int, ...], density: float) -> torch.Tensor:
    """bool occupancy with clustered structure: dense blobs of a coarse mask plus sparse noise."""
    g = torch.Generator().manual_seed(seed)
    coarse = torch.rand(shape[0], *(max(s // 4, 1) for s in shape[1:]), generator=g) < density
    blobs = coarse.repeat_interleave(4, 1).repeat_interleave(4, 2).repeat_interleave(4, 3)[:, : shape[1], : shape[2]]
    blobs = blobs[..., : shape[3]] & (torch.rand(shape, generator=g) < 0.5)
    return blobs | (torch.rand(shape, generator=g) < density / 20)


def numpy_pool(cube: np.ndarray, factor: int) -> np.ndarray:
    """any() over factor^3 blocks of bool [B, n, n, n] (or anisotropic via a tuple)."""
    fx, fy, fz = (factor,) * 3 if isinstance(factor, int) else factor
    b, x, y, z = cube.shape
    return cube.reshape(b, x // fx, fx, y // fy, fy, z // fz, fz).any(axis=(2, 4, 6))


def padded_cube(occ: torch.Tensor, depth: int) -> np.ndarray:
    n = 1 << depth
    cube = np.zeros((occ.shape[0], n, n, n), dtype=bool)
    cube[:, : occ.shape[1], : occ.shape[2], : occ.shape[3]] = occ.numpy()
    return cube


def check_structure(o: Octree) -> None:
    """Invariants every octree must satisfy: sorted keys, coordinates, parents, children, full levels."""
    assert o.num_nodes(0) == o.batch_size
    for d in range(o.depth + 1):
        bk = o.batch_key(d)
        assert bool((bk[1:] > bk[:-1]).all()), f"depth {d}: keys not strictly increasing"
        assert torch.equal(morton.decode(o.key[d], d), o.coord[d])
        assert bool(((o.coord[d] >= 0) & (o.coord[d] < (1 << d))).all())
        if d <= o.full_depth:
            assert o.num_nodes(d) == o.batch_size * 8**d
        if d < o.depth:
            split = o.split[d]
            assert torch.equal(o.child[d] >= 0, split)
            assert o.num_nodes(d + 1) == 8 * int(split.sum())
            assert torch.equal(o.child[d][split], torch.arange(int(split.sum())) * 8)
        else:
            assert bool((o.child[d] == -1).all())
        if d > 0:
            p = o.parent[d]
            rank = torch.arange(o.num_nodes(d)) - o.child[d - 1][p]
            assert bool(((rank >= 0) & (rank < 8)).all()), "children are not the 8 rows after child[parent]"
            assert torch.equal(o.key[d] >> 3, o.key[d - 1][p])
            assert torch.equal(o.coord[d] // 2, o.coord[d - 1][p])
            assert torch.equal(o.batch[d], o.batch[d - 1][p])


def test_morton_round_trip_and_child_order():
    g = torch.Generator().manual_seed(0)
    for depth in range(8):
        coord = torch.randint(0, 1 << depth, (500, 3), generator=g)
        key = morton.encode(coord, depth)
        assert torch.equal(morton.decode(key, depth), coord)
        assert bool((key < 8**depth).all())
    parent = torch.randint(0, 16, (50, 3), generator=g)
    children = 2 * parent[:, None] + morton.child_offsets()[None]
    keys = morton.encode(children.reshape(-1, 3), 5).reshape(50, 8)
    assert torch.equal(keys, 8 * morton.encode(parent, 4)[:, None] + torch.arange(8))
    # x is the most significant bit of each triple: (1,0,0) -> 4, (0,1,0) -> 2, (0,0,1) -> 1
    assert morton.encode(torch.eye(3, dtype=torch.int64), 1).tolist() == [4, 2, 1]
    with pytest.raises(ValueError):
        morton.encode(coord, 8)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_build_matches_dense_pooling(seed):
    occ = random_occupancy(seed, (3, 64, 64, 32), density=0.05)
    o = Octree.from_occupancy(occ, depth=6, full_depth=3)
    check_structure(o)
    cube = padded_cube(occ, 6)
    for d in range(7):
        flags = o.split[d].numpy()
        if d < 3:
            assert flags.all()
            continue
        pooled = numpy_pool(cube, 1 << (6 - d))
        assert flags.sum() == pooled.sum(), f"depth {d}: split count differs from dense pooling"
        c, b = o.coord[d].numpy(), o.batch[d].numpy()
        assert np.array_equal(flags, pooled[b, c[:, 0], c[:, 1], c[:, 2]])
        if d > 3:  # nodes exist exactly under the non-empty cells of the depth above
            parents = numpy_pool(cube, 1 << (7 - d))
            assert o.num_nodes(d) == 8 * parents.sum()


def test_dense_round_trip_and_split_grid():
    occ = random_occupancy(3, (2, 64, 64, 32), density=0.08)
    o = Octree.from_occupancy(occ)
    assert torch.equal(o.dense(6, shape=(64, 64, 32)), occ)
    grid = o.dense(5, shape=(32, 32, 16))
    assert grid.shape == (2, 32, 32, 16) and grid.dtype == torch.bool
    assert np.array_equal(grid.numpy(), numpy_pool(occ.numpy(), 2))
    assert not o.dense(5)[..., 16:].any(), "a 32-tall scene leaves the top half of the cube empty"
    values = torch.arange(o.num_nodes(4), dtype=torch.float32)[:, None].repeat(1, 3)
    assert torch.equal(o.gather_dense(4, o.dense(4, values)), values)


def test_split_grid_octree_equals_build_and_grow_equals_build():
    occ = random_occupancy(4, (2, 64, 64, 32), density=0.05)
    built = Octree.from_occupancy(occ)
    from_grid = Octree.from_split_grid(built.dense(5, shape=(32, 32, 16)), full_depth=3)
    assert from_grid.depth == 6
    assert bool(from_grid.split[6].all()), "a grown level is all candidates"
    finished = from_grid.with_leaf_flags(from_grid.gather_dense(6, padded_cube_t(occ)))
    grown = Octree.root(2, 3)
    for d in range(6):
        grown = grown.grow(built.split[d])
    grown = grown.with_leaf_flags(built.split[6])
    for o in (finished, grown):
        check_structure(o)
        for field in ("key", "coord", "batch", "parent", "child", "split"):
            for d in range(7):
                assert torch.equal(getattr(o, field)[d], getattr(built, field)[d]), (field, d)


def padded_cube_t(occ: torch.Tensor) -> torch.Tensor:
    return torch.from_numpy(padded_cube(occ, 6))


def test_batch_scenes_are_independent():
    occ = random_occupancy(5, (3, 32, 32, 16), density=0.1)
    together = Octree.from_occupancy(occ, depth=5, full_depth=2)
    for b in range(3):
        alone = Octree.from_occupancy(occ[b : b + 1], depth=5, full_depth=2)
        for d in range(6):
            mine = together.batch[d] == b
            assert torch.equal(together.key[d][mine], alone.key[d])
            assert torch.equal(together.split[d][mine], alone.split[d])


def test_empty_scene_and_errors():
    o = Octree.from_occupancy(torch.zeros(1, 64, 64, 32, dtype=torch.bool))
    assert [o.num_nodes(d) for d in range(7)] == [1, 8, 64, 512, 0, 0, 0]
    check_structure(o)
    with pytest.raises(ValueError):
        Octree.root(1, 3).grow(torch.tensor([False]))  # above full depth every node splits
    with pytest.raises(ValueError):
        Octree.root(2, 3).grow(torch.ones(3, dtype=torch.bool))
    with pytest.raises(ValueError):
        Octree.from_occupancy(torch.zeros(1, 65, 8, 8, dtype=torch.bool), depth=6)
    with pytest.raises(ValueError):
        Octree.from_occupancy(torch.zeros(1, 8, 8, 8, dtype=torch.bool), depth=3, full_depth=4)


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 2**31 - 1), depth=st.integers(1, 5), full=st.integers(0, 3),
       batch=st.integers(1, 3), p=st.floats(0.0, 1.0))
def test_grow_random_splits_keeps_invariants(seed, depth, full, batch, p):
    full = min(full, depth)
    g = torch.Generator().manual_seed(seed)
    o = Octree.root(batch, full)
    for d in range(depth):
        n = o.num_nodes(d)
        o = o.grow(torch.ones(n, dtype=torch.bool) if d < full else torch.rand(n, generator=g) < p)
    check_structure(o)
    assert bool(o.split[depth].all())


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device")
def test_cuda_matches_cpu():
    occ = random_occupancy(6, (2, 64, 64, 32), density=0.05)
    cpu = Octree.from_occupancy(occ)
    gpu = Octree.from_occupancy(occ.cuda())
    assert gpu.device.type == "cuda"
    for d in range(7):
        assert torch.equal(gpu.key[d].cpu(), cpu.key[d]) and torch.equal(gpu.split[d].cpu(), cpu.split[d])

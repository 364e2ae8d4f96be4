"""A batched octree in torch: per-depth Morton keys, coordinates, parents, children and split flags.

Conventions (those of O-CNN):
- depth 0 holds one root per scene; depths 0..full_depth are complete (every node exists);
- the nodes of depth d+1 are exactly the 8 children of the split nodes of depth d, so a level is
  stored in octree order, sorted by (batch, Morton key), and siblings are 8 consecutive rows:
  the children of node i of depth d are rows child[d][i] .. child[d][i] + 7 of depth d+1;
- `split[d][i]` says node i has children; it is True at every depth < full_depth and, built from
  an occupancy, True iff any voxel of the node's cube is occupied. At the deepest level (no children)
  it is the non-empty flag: the occupancy when built from one, True for a freshly grown level
  (every child of a split node is a candidate) until `with_leaf_flags` sets it.
A cube at depth d with integer coordinate c covers voxels [c * 2^(D-d), (c+1) * 2^(D-d)) of the
finest (depth D) grid. Coordinates are (x, y, z) with x outermost, z fastest. Device-agnostic.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import torch

from olsd_ros.octree import morton


@dataclass(frozen=True)
class Octree:
    """Levels 0..depth of a batch of octrees; every field is a tuple with one tensor per depth.

    key: int64 [N_d] Morton keys (without batch); coord: int64 [N_d, 3]; batch: int64 [N_d];
    parent: int64 [N_d] row of the parent in depth d-1 (-1 at depth 0); child: int64 [N_d] row of
    the first of the 8 children in depth d+1, -1 for leaves; split: bool [N_d] (see the module doc).
    """

    full_depth: int
    batch_size: int
    key: tuple[torch.Tensor, ...]
    coord: tuple[torch.Tensor, ...]
    batch: tuple[torch.Tensor, ...]
    parent: tuple[torch.Tensor, ...]
    child: tuple[torch.Tensor, ...]
    split: tuple[torch.Tensor, ...]

    @property
    def depth(self) -> int:
        """The deepest level present."""
        return len(self.key) - 1

    @property
    def device(self) -> torch.device:
        return self.key[0].device

    def num_nodes(self, depth: int) -> int:
        return self.key[depth].shape[0]

    def batch_key(self, depth: int) -> torch.Tensor:
        """int64 [N_d] keys with the batch index on top: strictly increasing along the level."""
        return morton.batch_key(self.key[depth], self.batch[depth], depth)

    def find(self, depth: int, batch_key: torch.Tensor) -> torch.Tensor:
        """Rows int64 [M] in level `depth` of the nodes with batch keys int64 [M]; -1 where absent."""
        keys = self.batch_key(depth)
        if keys.shape[0] == 0:
            return torch.full_like(batch_key, -1)
        pos = torch.searchsorted(keys, batch_key).clamp_(max=keys.shape[0] - 1)
        return torch.where(keys[pos] == batch_key, pos, torch.full_like(pos, -1))

    @classmethod
    def root(cls, batch_size: int, full_depth: int, device: torch.device | str | None = None) -> Octree:
        """Depth 0 only: one root per scene, flagged True (non-empty, as a freshly grown level)."""
        zeros = torch.zeros(batch_size, dtype=torch.int64, device=device)
        return cls(full_depth=full_depth, batch_size=batch_size, key=(zeros,),
                   coord=(torch.zeros(batch_size, 3, dtype=torch.int64, device=device),),
                   batch=(torch.arange(batch_size, device=device),), parent=(zeros - 1,), child=(zeros - 1,),
                   split=(torch.ones(batch_size, dtype=torch.bool, device=device),))

    def grow(self, split: torch.Tensor) -> Octree:
        """A copy one level deeper: the deepest level takes `split` (bool [N_depth]) and its split nodes get children.

        The new level's flags are True (candidates). At depths < full_depth every node must split.
        """
        d = self.depth
        if d + 1 > morton.MAX_DEPTH:
            raise ValueError(f"cannot grow past depth {morton.MAX_DEPTH}")
        if split.shape != self.key[d].shape:
            raise ValueError(f"split flags of depth {d}: expected [{self.num_nodes(d)}], got {tuple(split.shape)}")
        split = split.to(device=self.device, dtype=torch.bool)
        if d < self.full_depth and not bool(split.all()):
            raise ValueError(f"depth {d} < full depth {self.full_depth}: every node must split")
        parents = torch.nonzero(split).squeeze(1)
        child = torch.full_like(self.key[d], -1)
        child[parents] = torch.arange(parents.shape[0], device=self.device) * 8
        offsets = morton.child_offsets(self.device)
        new_coord = (2 * self.coord[d][parents])[:, None, :] + offsets[None]
        new_key = (self.key[d][parents] << 3)[:, None] | torch.arange(8, device=self.device)
        n = parents.shape[0] * 8
        return replace(
            self,
            key=self.key + (new_key.reshape(n),),
            coord=self.coord + (new_coord.reshape(n, 3),),
            batch=self.batch + (self.batch[d][parents].repeat_interleave(8),),
            parent=self.parent + (parents.repeat_interleave(8),),
            child=self.child[:d] + (child, torch.full((n,), -1, dtype=torch.int64, device=self.device)),
            split=self.split[:d] + (split, torch.ones(n, dtype=torch.bool, device=self.device)),
        )

    def with_leaf_flags(self, flags: torch.Tensor) -> Octree:
        """A copy whose deepest level's non-empty flags are `flags` (bool [N_depth]), e.g. predicted ones."""
        if flags.shape != self.key[-1].shape:
            raise ValueError(f"leaf flags: expected shape {tuple(self.key[-1].shape)}, got {tuple(flags.shape)}")
        return replace(self, split=self.split[:-1] + (flags.to(device=self.device, dtype=torch.bool),))

    def truncated(self, depth: int) -> Octree:
        """A copy with levels 0..depth; level `depth` keeps its split flags (now non-empty flags), loses children."""
        if not 0 <= depth <= self.depth:
            raise ValueError(f"truncation depth must be in 0..{self.depth}, got {depth}")
        if depth == self.depth:
            return self
        end = depth + 1
        return replace(self, key=self.key[:end], coord=self.coord[:end], batch=self.batch[:end],
                       parent=self.parent[:end], child=self.child[:depth] + (torch.full_like(self.child[depth], -1),),
                       split=self.split[:end])

    @classmethod
    def from_occupancy(cls, occupancy: torch.Tensor, depth: int = 6, full_depth: int = 3) -> Octree:
        """The octree of bool [B, X, Y, Z] (or [X, Y, Z]) occupancies, each side <= 2^depth (zero-padded to the cube).

        A node below full_depth splits iff its cube holds an occupied voxel; the depth-`depth` flags are the voxels.
        """
        if not 0 <= full_depth <= depth:
            raise ValueError(f"full depth must be in 0..depth={depth}, got {full_depth}")
        pyramid = occupancy_pyramid(occupancy, depth)
        octree = cls.root(pyramid[0].shape[0], full_depth, occupancy.device)
        for d in range(depth):
            octree = octree.grow(octree.split[d] if d < full_depth else octree.gather_dense(d, pyramid[d]))
        return octree.with_leaf_flags(octree.gather_dense(depth, pyramid[depth]))

    @classmethod
    def from_split_grid(cls, split_grid: torch.Tensor, full_depth: int = 3) -> Octree:
        """The octree of a coarse split grid bool [B, X, Y, Z] (or [X, Y, Z]), e.g. stage 1's 32x32x16 at depth 5.

        Levels up to the grid's depth d = ceil(log2(max side)) follow the grid (a node splits iff its cube holds a
        split cell); level d+1 holds all 8 children of every split depth-d node, flagged True.
        """
        depth = max(int(s - 1).bit_length() for s in split_grid.shape[-3:])
        octree = cls.from_occupancy(split_grid, depth, full_depth)
        return octree.grow(octree.split[depth])

    def gather_dense(self, depth: int, grid: torch.Tensor) -> torch.Tensor:
        """Values [N_depth, ...] of a grid [B, X, Y, Z, ...] at the level's node coordinates (the inverse of `dense`).

        The grid must cover every node (e.g. the full 2^depth cube).
        """
        c = self.coord[depth]
        return grid[self.batch[depth], c[:, 0], c[:, 1], c[:, 2]]

    def dense(self, depth: int, values: torch.Tensor | None = None,
              shape: tuple[int, int, int] | None = None) -> torch.Tensor:
        """Values [N_depth, ...] of a level (default: its split flags) painted into [B, X, Y, Z, ...].

        The grid is the 2^depth cube cropped to `shape` (e.g. (32, 32, 16) for the depth-5 split grid of the
        spec); cells without a node of that depth are zero. Cropping drops the nodes outside `shape`.
        """
        values = self.split[depth] if values is None else values
        n = 1 << depth
        x, y, z = shape if shape is not None else (n, n, n)
        c, b = self.coord[depth], self.batch[depth]
        inside = (c[:, 0] < x) & (c[:, 1] < y) & (c[:, 2] < z)
        out = values.new_zeros((self.batch_size, x, y, z) + tuple(values.shape[1:]))
        out[b[inside], c[inside, 0], c[inside, 1], c[inside, 2]] = values[inside]
        return out

    def to(self, device: torch.device | str) -> Octree:
        def move(levels: tuple[torch.Tensor, ...]) -> tuple[torch.Tensor, ...]:
            return tuple(t.to(device) for t in levels)

        return replace(self, key=move(self.key), coord=move(self.coord), batch=move(self.batch),
                       parent=move(self.parent), child=move(self.child), split=move(self.split))


def occupancy_pyramid(occupancy: torch.Tensor, depth: int) -> list[torch.Tensor]:
    """Non-empty flags bool [B, 2^d, 2^d, 2^d] of every depth d = 0..depth of bool [B, X, Y, Z] (or [X, Y, Z]).

    Each side must be <= 2^depth; the grid is zero-padded to the cube and pooled by any() over 2x2x2 blocks.
    """
    occ = occupancy.bool()
    if occ.dim() == 3:
        occ = occ[None]
    n = 1 << depth
    if occ.dim() != 4 or any(s > n for s in occ.shape[1:]):
        raise ValueError(f"occupancy: expected [B, X, Y, Z] with sides <= {n}, got {tuple(occupancy.shape)}")
    cube = occ.new_zeros(occ.shape[0], n, n, n)
    cube[:, : occ.shape[1], : occ.shape[2], : occ.shape[3]] = occ
    pyramid = [cube]
    for _ in range(depth):
        m = pyramid[0].shape[1] // 2
        pyramid.insert(0, pyramid[0].view(-1, m, 2, m, 2, m, 2).any(dim=(2, 4, 6)))
    return pyramid

"""The patch / graph VAE (paper §Patch-Based VAE).

Encoder: semantic grid [B, X, Y, Z] -> non-empty patches -> shared patch encoder -> features of the
depth-6 nodes of the patch octree (learned vectors for empty patches and for coarser leaves) ->
graph res-blocks on the depth-6 dual graph -> (optionally) downsample to depth 5 -> diagonal
Gaussian latent per node of the `depth_stop` graph.
Decoder: latent -> res-blocks; at every depth from depth_stop to 6 a shared split head predicts
which nodes split (at depth 6: which patches are non-empty), only split nodes are expanded to the
next depth, and the patch decoder turns the features of non-empty depth-6 nodes into voxel logits. Its widths
may differ from the encoder's (`decoder_channels`, `decoder_patch_hidden`: a wider decoder on a kept encoder).
Training decodes on the true structure; inference grows it from the split predictions or takes a
given one (stage 1's coarse grid fixes the octree down to depth 5).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, replace

import torch
from torch import nn

from olsd_ros.config import bf16_supported
from olsd_ros.nn import (
    GraphConv,
    GraphGroupNorm,
    GraphLinear,
    GraphResBlock,
    GraphUpsample,
    PatchDecoder,
    PatchEncoder,
    extract_patches,
    patches_at,
    scatter_patches,
)
from olsd_ros.nn.resample import GraphDownsample
from olsd_ros.octree.graphs import OctreeGraphs, conv_args
from olsd_ros.octree.octree import Octree

DEPTH = 6
ENCODER_PARTS = ("patch_encoder", "empty_patch", "leaf_embed", "conv_in", "enc", "down", "enc_norm", "to_moments")
"""The modules and parameters of GraphVAE that map a grid to its posterior (the rest decodes latents)."""


@dataclass(frozen=True)
class VAEConfig:
    num_classes: int
    patch: tuple[int, int, int]
    full_depth: int = 3
    depth_stop: int = 5
    channels: tuple[int, int] = (32, 64)  # at depth 6 and depth 5
    latent_dim: int = 16
    resblocks: int = 1
    groups: int = 8
    patch_embed: int = 16
    patch_hidden: int = 32
    cross_depth: bool = True
    decoder_channels: tuple[int, int] | None = None  # at depth 6 and depth 5; None: `channels`
    decoder_patch_hidden: int | None = None  # None: `patch_hidden`

    @classmethod
    def from_mapping(cls, sizes: dict) -> VAEConfig:
        """From a config file's mapping (lists where the fields are tuples)."""
        tuples = {k: tuple(v) for k, v in sizes.items() if k in ("patch", "channels", "decoder_channels") and v}
        return cls(**{**sizes, **tuples})

    def encoder_sizes(self) -> VAEConfig:
        """This config with the decoder-only sizes unset: equal for two VAEs whose encoders are interchangeable."""
        return replace(self, decoder_channels=None, decoder_patch_hidden=None)

    def channel(self, depth: int) -> int:
        return self.channels[DEPTH - depth]

    def decoder_channel(self, depth: int) -> int:
        return (self.decoder_channels or self.channels)[DEPTH - depth]


@dataclass
class Posterior:
    """Diagonal Gaussian over the latent graph: mean, logvar [N, latent_dim]."""

    mean: torch.Tensor
    logvar: torch.Tensor

    def sample(self) -> torch.Tensor:
        return self.mean + torch.randn_like(self.mean) * torch.exp(0.5 * self.logvar)

    def kl(self) -> torch.Tensor:
        """KL to N(0, I), averaged over nodes and channels."""
        return 0.5 * (self.mean.pow(2) + self.logvar.exp() - 1.0 - self.logvar).mean()


@dataclass
class Decoded:
    """split_logits[d]: [N_d] for the nodes of octree level d; voxel_logits [P, C, px, py, pz] for the
    patches of `patch_nodes` (rows of octree level 6); graphs: the structure decoded on."""

    split_logits: dict[int, torch.Tensor]
    voxel_logits: torch.Tensor
    patch_nodes: torch.Tensor
    graphs: OctreeGraphs


def _blocks(cfg: VAEConfig, depth: int, n: int, c: int) -> nn.ModuleList:
    types = depth - cfg.full_depth + 1
    return nn.ModuleList([GraphResBlock(c, c, types, cfg.groups) for _ in range(n)])


def _split_head(c: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(c, 32), nn.SiLU(), nn.Linear(32, 1))


class GraphVAE(nn.Module):
    """See the module doc. Shapes: grid [B, X, Y, Z] int learning ids with X/px, Y/py, Z/pz = 64, 64, 32."""

    def __init__(self, cfg: VAEConfig) -> None:
        super().__init__()
        if cfg.depth_stop not in (5, 6):
            raise ValueError(f"depth_stop must be 5 or 6, got {cfg.depth_stop}")
        self.cfg = cfg
        c6, types6 = cfg.channel(6), DEPTH - cfg.full_depth + 1
        self.patch_encoder = PatchEncoder(cfg.num_classes, cfg.patch, c6, cfg.patch_embed, cfg.patch_hidden)
        self.empty_patch = nn.Parameter(torch.zeros(c6))
        self.leaf_embed = nn.Embedding(types6, c6)
        self.conv_in = GraphConv(c6, c6, num_node_types=types6)
        self.enc = nn.ModuleDict({"6": _blocks(cfg, 6, cfg.resblocks, c6)})
        stop, dc = cfg.depth_stop, cfg.decoder_channel
        if stop == 5:
            self.down = GraphDownsample(c6, cfg.channel(5))
            self.enc["5"] = _blocks(cfg, 5, cfg.resblocks, cfg.channel(5))
            self.up = GraphUpsample(dc(5), dc(6))
        c_stop = cfg.channel(stop)
        self.enc_norm = GraphGroupNorm(c_stop, math.gcd(cfg.groups, c_stop))
        self.to_moments = GraphLinear(c_stop, 2 * cfg.latent_dim)
        self.from_latent = GraphLinear(cfg.latent_dim, dc(stop))
        self.mid = _blocks(cfg, stop, cfg.resblocks, dc(stop))
        self.dec = nn.ModuleDict({str(d): _blocks(cfg, d, cfg.resblocks, dc(d)) for d in range(stop, DEPTH + 1)})
        self.split_heads = nn.ModuleDict({str(d): _split_head(dc(d)) for d in range(stop, DEPTH + 1)})
        hidden = cfg.decoder_patch_hidden or cfg.patch_hidden
        self.patch_decoder = PatchDecoder(dc(6), cfg.num_classes, cfg.patch, hidden)

    def use_bf16_decoding(self, enabled: bool) -> bool:
        """Run the patch decoder's GEMMs in bfloat16 at inference (`PatchDecoder.low_precision`) where the
        device supports it natively; returns whether it now does."""
        device = next(self.patch_decoder.parameters()).device
        self.patch_decoder.low_precision = enabled and bf16_supported(device)
        return self.patch_decoder.low_precision

    @property
    def resizable_keys(self) -> tuple[str, ...]:
        """State-dict prefixes of the decoder, which `decoder_channels` / `decoder_patch_hidden` may resize: a
        trainer's --init-from leaves the resized tensors at their fresh initialization."""
        return tuple(f"{name}." for name, _ in self.named_children() if name not in ENCODER_PARTS)

    def encoder_state(self) -> dict[str, torch.Tensor]:
        """The state-dict entries of ENCODER_PARTS: what fixes the latents a grid encodes to."""
        return {k: v for k, v in self.state_dict().items() if k.split(".")[0] in ENCODER_PARTS}

    def encoder_sha256(self) -> str:
        """sha256 over the names, dtypes, shapes and bytes of `encoder_state()` (float32 on the CPU)."""
        digest = hashlib.sha256()
        for name, value in sorted(self.encoder_state().items()):
            t = value.detach().to("cpu", torch.float32).contiguous()
            digest.update(f"{name}:{tuple(t.shape)};".encode())
            digest.update(t.numpy().tobytes())
        return digest.hexdigest()

    def freeze_encoder(self) -> None:
        """Stop gradients into ENCODER_PARTS (train the decoder on fixed latents)."""
        for name, p in self.named_parameters():
            if name.split(".")[0] in ENCODER_PARTS:
                p.requires_grad_(False)

    # ---- structure ---------------------------------------------------------------------------
    def patch_octree(self, grid: torch.Tensor) -> Octree:
        """The octree of the grid's non-empty patches (depth 6 = the patch grid padded to 64^3)."""
        _, _, nonempty = extract_patches(grid, self.cfg.patch)
        return Octree.from_occupancy(nonempty, DEPTH, self.cfg.full_depth)

    @staticmethod
    def patch_coords(octree: Octree, nodes: torch.Tensor) -> torch.Tensor:
        """(b, i, j, k) int64 [P, 4] patch coordinates of rows `nodes` of octree level 6."""
        return torch.cat([octree.batch[DEPTH][nodes, None], octree.coord[DEPTH][nodes]], dim=1)

    def graphs_for(self, octree: Octree) -> OctreeGraphs:
        return OctreeGraphs.build(octree, range(self.cfg.depth_stop, DEPTH + 1), self.cfg.cross_depth)

    # ---- encoder -----------------------------------------------------------------------------
    def input_features(self, grid: torch.Tensor, graphs: OctreeGraphs) -> torch.Tensor:
        """[N_6, C]: patch codes for non-empty depth-6 nodes, learned vectors for empty ones and for leaves."""
        g, octree = graphs.graphs[DEPTH], graphs.octree
        x = self.leaf_embed(g.node_type)
        level = graphs.level_rows(DEPTH)
        x[level] = self.empty_patch.to(x.dtype)
        nodes = torch.nonzero(octree.split[DEPTH]).squeeze(1)
        if nodes.numel():
            x[level.start + nodes] = self.patch_encoder(patches_at(grid, self.patch_coords(octree, nodes),
                                                                   self.cfg.patch))
        return x

    def encode(self, grid: torch.Tensor) -> tuple[Posterior, OctreeGraphs]:
        """Posterior over the depth_stop graph's nodes, and the graphs of the grid's own structure."""
        graphs = self.graphs_for(self.patch_octree(grid))
        g6 = graphs.graphs[DEPTH]
        h = self.conv_in(self.input_features(grid, graphs), *conv_args(g6)[:3])
        for block in self.enc["6"]:
            h = block(h, *conv_args(g6), grid.shape[0])
        if self.cfg.depth_stop == 5:
            g5 = graphs.graphs[5]
            h = self.down(h, graphs.resample[DEPTH])
            for block in self.enc["5"]:
                h = block(h, *conv_args(g5), grid.shape[0])
        g = graphs.graphs[self.cfg.depth_stop]
        h = torch.nn.functional.silu(self.enc_norm(h, g.batch, grid.shape[0]))
        mean, logvar = self.to_moments(h).chunk(2, dim=1)
        return Posterior(mean, logvar.clamp(-20.0, 10.0)), graphs

    # ---- decoder -----------------------------------------------------------------------------
    def _head(self, depth: int, h: torch.Tensor, graphs: OctreeGraphs) -> torch.Tensor:
        return self.split_heads[str(depth)](h[graphs.level_rows(depth)]).squeeze(1)

    def decode(self, z: torch.Tensor, graphs: OctreeGraphs, known_depth: int = DEPTH) -> Decoded:
        """Decode latents z [N_stop, latent_dim] on `graphs` (built to depth_stop at least).

        The split flags of octree levels <= known_depth are taken from graphs.octree (training: the truth,
        known_depth 6; inference: stage 1's octree, known_depth 5); deeper levels grow from the split heads.
        """
        b = graphs.octree.batch_size
        stop = self.cfg.depth_stop
        graphs = graphs.truncated(max(known_depth, stop))
        h = self.from_latent(z)
        for block in self.mid:
            h = block(h, *conv_args(graphs.graphs[stop]), b)
        logits: dict[int, torch.Tensor] = {}
        split = graphs.octree.split[stop]
        for d in range(stop, DEPTH + 1):
            if d > stop:
                if d not in graphs.graphs:
                    graphs = graphs.deepen(split)
                h = self.up(h, graphs.resample[d])
            g = graphs.graphs[d]
            for block in self.dec[str(d)]:
                h = block(h, *conv_args(g), b)
            logits[d] = self._head(d, h, graphs)
            split = graphs.octree.split[d] if d <= known_depth else logits[d] > 0
        patch_nodes = torch.nonzero(split).squeeze(1)
        voxel_logits = self.patch_decoder(h[graphs.level_rows(DEPTH)][patch_nodes])
        return Decoded(logits, voxel_logits, patch_nodes, graphs)

    def forward(self, grid: torch.Tensor, sample: bool = True) -> tuple[Posterior, Decoded]:
        posterior, graphs = self.encode(grid)
        z = posterior.sample() if sample else posterior.mean
        return posterior, self.decode(z, graphs, DEPTH)

    # ---- grids -------------------------------------------------------------------------------
    def to_grid(self, decoded: Decoded, grid_shape: tuple[int, int, int, int]) -> torch.Tensor:
        """uint8 learning ids [B, X, Y, Z] from decoded patches (empty elsewhere)."""
        coords = self.patch_coords(decoded.graphs.octree, decoded.patch_nodes)
        return scatter_patches(decoded.voxel_logits.argmax(1).to(torch.uint8), coords, grid_shape)

    def to_evidence(self, decoded: Decoded, grid_shape: tuple[int, int, int, int]) -> torch.Tensor:
        """uint8 [B, X, Y, Z, 2] the decoder's confidence x 255 per voxel: P(occupied) = 1 - P(empty) and the
        probability of the likeliest non-empty class (0 outside decoded patches)."""
        coords = self.patch_coords(decoded.graphs.octree, decoded.patch_nodes)
        probs = decoded.voxel_logits.softmax(1)
        channels = (1.0 - probs[:, 0], probs[:, 1:].amax(1))
        return torch.stack([scatter_patches((c * 255.0).round().to(torch.uint8), coords, grid_shape)
                            for c in channels], -1)


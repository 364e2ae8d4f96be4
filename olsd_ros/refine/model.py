"""The observation-aware refinement head (issue 11 item 6): a light network after the VAE decoder that sees the
scan's fine evidence next to the decoded completion and re-labels the voxels near its surfaces.

Per voxel it reads one learned embedding of (the completion's class, the scan's fine tri-state); the embeddings
are folded into a bird's-eye view (height x features as channels), squeezed by a 1x1 conv, passed through a
small 2D U-Net (olsd_ros.lmscnet.model) and lifted back to `head_channels` features per voxel by a 1x1 conv.
A linear classifier gives the logits, plus a learned table of the input class (`prior` x identity at start), so
an untrained head returns the completion and training learns the corrections: the unobserved voxels of a partly
seen patch, the patches the decoder invented. Only the candidate voxels are classified: not carved free (carved
ones are emptied by the observation law anyway) and within `reach` voxels (x, y; one in z) of an occupied voxel
of the completion; the others keep the completion's value, which keeps dense [C, X, Y, Z] tensors out of memory.
With `evidence` channels (2) the head also reads the decoder's confidence per voxel (P(occupied), P(likeliest
class); vae.model.GraphVAE.to_evidence): added to the embedding before the BEV, and, with the voxel's features,
through a small MLP to its logits; both start at zero, so a head grown from one without evidence
(`optional_keys`) first gives what that one gave. With `mirror` it decides on the mean of its probabilities for the
scene and for its mirror image in y (the augmentation it trains with): twice the head's cost.

completion uint8 [B, X, Y, Z] learning ids (IGNORE allowed), visibility uint8 [B, X, Y, Z] {UNKNOWN, FREE,
OCCUPIED}, evidence uint8 [B, X, Y, Z, evidence] probabilities x 255 (0 outside decoded patches).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from olsd_ros.grid.carving import FREE, OCCUPIED
from olsd_ros.lmscnet.model import BEVUNet
from olsd_ros.taxonomy import IGNORE

VISIBILITY_STATES = 3
EVIDENCE_HIDDEN = 16
ROW_CHUNK = 32768  # candidate voxels refine classifies at a time: [32768, C] logits stay in the cache (3x faster)
GROWN_FROM_LEVELS = 3  # the U-Net depth of the heads a deeper one may be grown from (optional_keys)


class RefineHead(nn.Module):
    """See the module doc. X, Y divisible by 2^(len(channels) - 1)."""

    def __init__(self, height: int, num_classes: int, embed: int = 4, squeeze: int = 32,
                 channels: Sequence[int] = (16, 32, 48), groups: int = 8, head_channels: int = 4,
                 reach: int = 2, prior: float = 4.0, threshold: float = 0.5, evidence: int = 0,
                 mirror: bool = False) -> None:
        super().__init__()
        self.height, self.num_classes, self.reach, self.features = height, num_classes, reach, head_channels
        self.threshold, self.evidence, self.mirror = threshold, evidence, mirror
        self.factor = 2 ** (len(channels) - 1)
        self.embed = nn.Embedding((num_classes + 1) * VISIBILITY_STATES, embed)  # class row num_classes: IGNORE
        self.squeeze = nn.Linear(height * embed, squeeze)  # a 1x1 conv over the BEV, on columns [.., Z * E]
        self.unet = BEVUNet(squeeze, channels, groups)
        self.lift = nn.Linear(channels[0], height * head_channels)  # a 1x1 conv; outputs ordered (z, feature)
        self.classifier = nn.Linear(head_channels, num_classes)
        self.class_prior = nn.Embedding(num_classes + 1, num_classes)
        with torch.no_grad():
            self.class_prior.weight.zero_()
            self.class_prior.weight[:num_classes].fill_diagonal_(prior)
        if evidence:
            self.evidence_embed = nn.Linear(evidence, embed, bias=False)
            self.evidence_logits = nn.Sequential(nn.Linear(head_channels + evidence, EVIDENCE_HIDDEN), nn.ReLU(),
                                                 nn.Linear(EVIDENCE_HIDDEN, num_classes))
            with torch.no_grad():
                for layer in (self.evidence_embed, self.evidence_logits[2]):
                    for w in layer.parameters():
                        w.zero_()

    @property
    def optional_keys(self) -> tuple[str, ...]:
        """State-dict keys a head grown from a smaller one may lack; they keep their start: the evidence layers
        (zero, so the grown head first gives what the smaller one gave) and the U-Net's levels below its first
        three (random: a warm start, not the same head; the sizes of the levels both have must agree)."""
        levels = range(GROWN_FROM_LEVELS - 1, len(self.unet.downs))
        deeper = tuple(f"unet.{part}.{i}." for part in ("downs", "ups") for i in levels)
        return tuple(k for k in self.state_dict() if k.startswith(("evidence_", *deeper)))

    def check(self, completion: torch.Tensor, visibility: torch.Tensor, evidence: torch.Tensor | None) -> None:
        """ValueError unless both are [B, X, Y, height] with X, Y divisible by the U-Net's factor, and evidence
        [B, X, Y, height, self.evidence] when the head reads it."""
        shape = tuple(completion.shape)
        if (completion.dim() != 4 or shape != tuple(visibility.shape) or shape[3] != self.height
                or any(s % self.factor for s in shape[1:3])):
            raise ValueError(f"refine head needs completion and visibility [B, X, Y, {self.height}] with X, Y "
                             f"divisible by {self.factor}, got {shape} and {tuple(visibility.shape)}")
        if self.evidence and (evidence is None or tuple(evidence.shape) != (*shape, self.evidence)):
            got = None if evidence is None else tuple(evidence.shape)
            raise ValueError(f"refine head reads the decoder's evidence [B, X, Y, Z, {self.evidence}] "
                             f"(Completion.evidence), got {got}")

    def classes(self, completion: torch.Tensor) -> torch.Tensor:
        """int32 [B, X, Y, Z]: learning ids with IGNORE mapped to row num_classes."""
        ids = completion.to(torch.int32)
        return torch.where(ids == IGNORE, self.num_classes, ids.clamp_max(self.num_classes - 1))

    def candidates(self, completion: torch.Tensor, visibility: torch.Tensor) -> torch.Tensor:
        """bool [B, X, Y, Z]: the voxels the head classifies (module doc)."""
        return candidates(completion, visibility, self.reach)

    def lifted(self, ids: torch.Tensor, visibility: torch.Tensor, evidence: torch.Tensor | None = None,
               mirrored: bool = False) -> torch.Tensor:
        """float [B * X * Y * Z, head_channels] (row-major voxels): the per-voxel features before their ReLU;
        `mirrored`: those the head gives the mirror image in y, mapped back to the input's voxels."""
        if mirrored:
            flipped = self.lifted(ids.flip(2), visibility.flip(2), None if evidence is None else evidence.flip(2))
            return flipped.reshape(*ids.shape, self.features).flip(2).reshape(-1, self.features)
        x = self.embed(ids * VISIBILITY_STATES + visibility.to(torch.int32).clamp_max(VISIBILITY_STATES - 1))
        if self.evidence:
            x = x + self.evidence_embed(_probabilities(evidence))
        b, nx, ny, nz, e = x.shape
        bev = self.squeeze(x.reshape(b, nx, ny, nz * e)).permute(0, 3, 1, 2)  # [B, squeeze, X, Y]
        return self.lift(self.unet(bev).permute(0, 2, 3, 1)).reshape(-1, self.features)  # (z, feature) order

    def voxel_logits(self, completion: torch.Tensor, visibility: torch.Tensor, voxels: torch.Tensor,
                     evidence: torch.Tensor | None = None, mirrored: bool = False) -> torch.Tensor:
        """Class logits [M, C] at the True voxels of bool voxels [B, X, Y, Z] (row-major order), the input-class
        prior included; only those M rows are activated and classified. `mirrored`: the logits the head gives
        these voxels in the mirror image of the scene in y."""
        self.check(completion, visibility, evidence)
        ids = self.classes(completion)
        rows = voxels.reshape(-1).nonzero().squeeze(1)
        return self.row_logits(self.lifted(ids, visibility, evidence, mirrored), ids, rows, evidence)

    def row_logits(self, lifted: torch.Tensor, ids: torch.Tensor, rows: torch.Tensor,
                   evidence: torch.Tensor | None = None) -> torch.Tensor:
        """Class logits [M, C] of the voxels at flat indices `rows` int64 [M], from `lifted`'s features (float
        [B * X * Y * Z, head_channels]), the input classes `ids` int32 [B, X, Y, Z] and the evidence."""
        prior = (self.class_prior.weight + self.classifier.bias).index_select(0, ids.reshape(-1)[rows])
        features = F.relu(lifted.index_select(0, rows))
        logits = torch.addmm(prior, features, self.classifier.weight.t())
        if self.evidence:
            local = _probabilities(evidence.reshape(-1, self.evidence).index_select(0, rows))
            logits = logits + self.evidence_logits(torch.cat([features, local], 1))
        return logits

    @torch.no_grad()
    def candidate_probabilities(self, completion: torch.Tensor, visibility: torch.Tensor,
                                evidence: torch.Tensor | None = None,
                                mirror: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """(candidate voxels bool [B, X, Y, Z], their class probabilities float [M, C] in row-major order); with
        `mirror` the mean of those of the inputs and of their mirror image in y (the mirror the head trains with)."""
        voxels = self.candidates(completion, visibility)
        probs = self.voxel_logits(completion, visibility, voxels, evidence).softmax(1)
        if mirror:
            probs = (probs + self.voxel_logits(completion, visibility, voxels, evidence, mirrored=True).softmax(1)) / 2
        return voxels, probs

    def decide(self, completion: torch.Tensor, visibility: torch.Tensor, voxels: torch.Tensor, probs: torch.Tensor,
               threshold: float | None = None) -> torch.Tensor:
        """uint8 [B, X, Y, Z]: at the candidate voxels, occupied where the classes other than empty have more
        than `threshold` (default: the head's) of the probability, with the likeliest of them; the completion
        elsewhere (carved voxels empty)."""
        out = carved_emptied(completion, visibility)
        out[voxels] = decision(probs, self.threshold if threshold is None else threshold)
        return out

    @torch.no_grad()
    def refine(self, completion: torch.Tensor, visibility: torch.Tensor,
               evidence: torch.Tensor | None = None) -> torch.Tensor:
        """uint8 [B, X, Y, Z]: `decide` at the head's threshold, on the mirror-averaged probabilities if
        `mirror`. At threshold 0.5 this recalls more than the argmax over all classes (where empty competes with
        each class alone): +0.8 IoU on the validation frames of the first kitti head; `olsd refine eval` scores a
        range of thresholds. The candidates are classified ROW_CHUNK at a time, so that their logits stay in the
        CPU's cache (the same values as one pass)."""
        self.check(completion, visibility, evidence)
        ids = self.classes(completion)
        views = [self.lifted(ids, visibility, evidence, mirrored) for mirrored in (False, True)[:1 + self.mirror]]
        rows = self.candidates(completion, visibility).reshape(-1).nonzero().squeeze(1)
        out = carved_emptied(completion, visibility)
        flat = out.view(-1)
        for chunk in rows.split(ROW_CHUNK):
            probs = sum(self.row_logits(v, ids, chunk, evidence).softmax(1) for v in views) / len(views)
            flat[chunk] = decision(probs, self.threshold)
        return out


def carved_emptied(completion: torch.Tensor, visibility: torch.Tensor) -> torch.Tensor:
    """uint8 [B, X, Y, Z]: the completion with the carved (FREE) voxels emptied: what the head starts from."""
    return torch.where(visibility == FREE, 0, completion).to(torch.uint8)


def decision(probs: torch.Tensor, threshold: float) -> torch.Tensor:
    """uint8 [M]: for class probabilities float [M, C], the likeliest class other than empty where those classes
    hold more than `threshold` of the probability, else 0 (empty)."""
    return torch.where(probs[:, 0] < 1.0 - threshold, probs[:, 1:].argmax(1) + 1, 0).to(torch.uint8)


def _probabilities(evidence: torch.Tensor) -> torch.Tensor:
    """float in [0, 1] of uint8 evidence (probabilities x 255)."""
    return evidence.float() / 255.0


def candidates(completion: torch.Tensor, visibility: torch.Tensor, reach: int) -> torch.Tensor:
    """bool [B, X, Y, Z]: uncarved voxels within `reach` voxels (x, y; one in z) of an occupied voxel of the
    completion or a hit."""
    near = (completion != 0) | (visibility == OCCUPIED)
    for axis, r in ((1, reach), (2, reach), (3, 1)):
        near = dilate(near, axis, r)
    return near & (visibility != FREE)


def dilate(mask: torch.Tensor, axis: int, r: int) -> torch.Tensor:
    """bool mask grown by r voxels both ways along `axis` (OR of shifted copies)."""
    out, n = mask.clone(), mask.shape[axis]
    for s in range(1, min(r, n - 1) + 1):
        out.narrow(axis, s, n - s).logical_or_(mask.narrow(axis, 0, n - s))
        out.narrow(axis, 0, n - s).logical_or_(mask.narrow(axis, s, n - s))
    return out


def observed(grid: torch.Tensor, completion: torch.Tensor, visibility: torch.Tensor) -> torch.Tensor:
    """grid uint8 [B, X, Y, Z] with the observation applied: a hit voxel the head emptied keeps the completion's
    class; carved voxels are already empty (the head never labels them)."""
    return torch.where((visibility == OCCUPIED) & (grid == 0), completion, grid)

"""The completion pipeline (no ROS): cloud -> grid -> structure -> graph -> latents -> voxels.

`CompletionPipeline.from_pretrained(model_dir)` loads `vae/`, `structure/` and `latent/` stage
directories. `complete` runs structure diffusion conditioned on the scan's coarse evidence and / or blended
with its coarse cells (`conditioning`), latent diffusion on the dual octree graph blended with the latents of
the labeled input voxels, and the VAE decoder; then the observation is applied voxel by voxel (hit voxels
occupied and labeled where the scan has labels, ray-carved voxels empty: grid/observation.py). `generate` is
the same with nothing known; `extend` outpaints a scene shifted along x. Results are uint8 learning-id grids
[X, Y, Z] of the spec with per-stage timings (ms). The same seed gives the same result on the same device.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import torch

from olsd_ros.checkpoint import CheckpointError, describes_weights
from olsd_ros.config import resolve_device
from olsd_ros.diffusion import RePaint
from olsd_ros.errors import DataFormatError, OlsdError
from olsd_ros.grid import carving
from olsd_ros.grid import voxelize as vz
from olsd_ros.grid.clean import clean_points
from olsd_ros.grid.observation import enforce_observation, fill_unseen
from olsd_ros.latent.blend import known_latents, seen_share
from olsd_ros.latent.condition import cell_condition
from olsd_ros.latent.graphs import LATENT_DEPTH, latent_graphs
from olsd_ros.latent.model import LatentModel
from olsd_ros.models_dir import (
    AUTO_CONDITIONING,
    CONDITIONING_MODES,
    FALLBACK_STEPS,
    GENERATION_FALLBACK_STEPS,
    STAGES,
    carving_margin,
    check_model_dir,
    decoder_bf16,
    default_steps,
    front_end_fill,
    generation_steps,
    stage_path,
)
from olsd_ros.octree.graphs import OctreeGraphs
from olsd_ros.options import DEFAULT_OPTIONS, SamplingOptions
from olsd_ros.refine.pretrained import STAGE as REFINE_STAGE
from olsd_ros.refine.pretrained import Refiner
from olsd_ros.segment.model import STAGE as SEGMENT_STAGE
from olsd_ros.segment.model import Segmenter
from olsd_ros.spec import SceneSpec, get_spec
from olsd_ros.structure.condition import FEATURE_REACH, scan_features
from olsd_ros.structure.masks import condition_from_state
from olsd_ros.structure.model import StructureModel
from olsd_ros.taxonomy import IGNORE
from olsd_ros.vae.model import GraphVAE
from olsd_ros.vae.pretrained import load_vae


@dataclass
class Completion:
    """grid: uint8 [X, Y, Z] learning ids (the first sample); observed: uint8 [X, Y, Z] the voxelized input
    (IGNORE where hit without a label); uncertainty: float32 [X, Y, Z] share of samples disagreeing with the
    per-voxel majority (None for one sample); split_grid: bool [32, 32, 16] stage 1's structure;
    visibility: uint8 [X, Y, Z] the scan's fine tri-state {UNKNOWN, FREE, OCCUPIED} that was applied (None:
    nothing observed); evidence: uint8 [X, Y, Z, 2] the decoder's confidence of the first sample
    (GraphVAE.to_evidence; None unless asked for or read by the refinement head); filled: bool [X, Y, Z] the voxels
    of the first sample that the front end's completion filled (front_end_fill; None without a fill)."""

    grid: np.ndarray
    observed: np.ndarray
    split_grid: np.ndarray
    timings_ms: dict[str, float]
    uncertainty: np.ndarray | None = None
    notes: list[str] = field(default_factory=list)
    visibility: np.ndarray | None = None
    evidence: np.ndarray | None = None
    filled: np.ndarray | None = None


class _Timer:
    def __init__(self, device: torch.device) -> None:
        self.device, self.ms = device, {}

    @contextmanager
    def __call__(self, stage: str) -> Iterator[None]:
        t0 = time.perf_counter()
        yield
        if self.device.type == "cuda":
            torch.cuda.synchronize(self.device)
        self.ms[stage] = self.ms.get(stage, 0.0) + (time.perf_counter() - t0) * 1e3


def _majority(grids: torch.Tensor, num_classes: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Per-voxel majority [X, Y, Z] of grids [S, X, Y, Z] and the share of samples disagreeing with it."""
    votes = torch.nn.functional.one_hot(grids.long(), num_classes).sum(0)
    mode = votes.argmax(-1)
    return mode.to(torch.uint8), 1.0 - votes.max(-1).values.float() / grids.shape[0]


class CompletionPipeline:
    """Structure model + latent model + VAE of one scene spec, on one device."""

    def __init__(self, spec: SceneSpec, vae: GraphVAE, structure: StructureModel, latent: LatentModel,
                 device: torch.device, segmenter: Segmenter | None = None,
                 default_steps: tuple[int, int] = (FALLBACK_STEPS, FALLBACK_STEPS),
                 refiner: Refiner | None = None, carving_margin: str = "voxel",
                 generation_steps: tuple[int, int] = (GENERATION_FALLBACK_STEPS, GENERATION_FALLBACK_STEPS),
                 front_end_fill: bool = False) -> None:
        self.spec, self.vae, self.structure, self.latent, self.device = spec, vae, structure, latent, device
        self.segmenter, self.default_steps, self.refiner = segmenter, default_steps, refiner
        self.carving_margin = carving_margin  # grid.carving.MARGINS: how rays carve, as the stages were trained
        self.generation_steps = generation_steps  # (structure, latent) DDIM steps of `generate` where 0 is given
        self.front_end_fill = front_end_fill  # the front end's completion fills the decoded one (models_dir)

    @classmethod
    def from_pretrained(cls, model_dir: str | Path, device: str = "auto",
                        spec_name: str | None = None) -> CompletionPipeline:
        """Load `model_dir/{vae,structure,latent}` and the optional segment/ and refine/ (their own folders or
        those stages.yaml names; of the preset `spec_name` if given, e.g. "kitti");
        CheckpointError / OlsdError naming the file and what is wrong."""
        model_dir = check_model_dir(model_dir)
        dev = resolve_device(device)
        dirs = {s: stage_path(model_dir, s) for s in (*STAGES, SEGMENT_STAGE, REFINE_STAGE)}
        with describes_weights(dirs["structure"]):
            structure = StructureModel.from_pretrained(dirs["structure"], dev, spec_name)
            spec = get_spec(str(structure.spec))
        with describes_weights(dirs["vae"]):
            vae = load_vae(dirs["vae"], dev, spec.name)
        vae.use_bf16_decoding(decoder_bf16(model_dir))
        with describes_weights(dirs["latent"]):
            latent = LatentModel.from_pretrained(dirs["latent"], dev, spec.name)
        latent.check_vae(dirs["vae"])
        if vae.cfg.depth_stop != LATENT_DEPTH:
            raise CheckpointError(f"{dirs['vae']}: the pipeline needs a VAE with depth_stop {LATENT_DEPTH} "
                                  f"(latents on stage 1's depth-5 graph), got {vae.cfg.depth_stop}")
        segmenter = None
        if (dirs[SEGMENT_STAGE] / "config.yaml").is_file():
            segmenter = Segmenter.from_pretrained(dirs[SEGMENT_STAGE], dev, spec.name)
        refiner = None
        if (dirs[REFINE_STAGE] / "config.yaml").is_file():
            refiner = Refiner.from_pretrained(model_dir, dev, spec.name)
        return cls(spec, vae, structure, latent, dev, segmenter, default_steps(model_dir), refiner,
                   carving_margin(model_dir), generation_steps(model_dir), front_end_fill(model_dir))

    # ---- inputs --------------------------------------------------------------------------------
    def _points(self, points: np.ndarray, labels: np.ndarray | None, max_range: float,
                notes: list[str]) -> tuple[np.ndarray, np.ndarray | None]:
        n = len(vz.check_points(points, "points"))
        if labels is not None:
            labels = np.asarray(labels)
            if labels.shape != (n,):
                raise DataFormatError(f"labels: expected [{n}] (one learning id per point), got {labels.shape}")
            if labels.size and not np.all((labels < self.spec.num_classes) | (labels == IGNORE)):
                raise DataFormatError(f"labels: learning ids must be < {self.spec.num_classes} or {IGNORE}")
        clean = clean_points(points, max_range)
        notes.extend(clean.notes())
        return clean.xyz, (labels[clean.keep] if labels is not None else None)

    def _checked_structure(self, split_grid: np.ndarray) -> np.ndarray:
        split_grid = np.asarray(split_grid, dtype=bool)
        if split_grid.shape != self.spec.coarse:
            raise DataFormatError(f"split grid: expected {self.spec.coarse}, got {split_grid.shape}")
        return split_grid

    def conditioning(self, mode: str) -> str:
        """The stage-1 conditioning `mode` resolves to for this pipeline (learned, blend or both); OlsdError
        when the structure model cannot do it."""
        if mode not in CONDITIONING_MODES:
            raise OlsdError(f"unknown conditioning {mode!r}; choose one of {CONDITIONING_MODES}")
        if mode == "auto":
            return AUTO_CONDITIONING["structure"] if self.structure.conditional else "blend"
        if mode != "blend" and not self.structure.conditional:
            raise OlsdError(f"conditioning {mode!r} needs a scan-conditioned structure model, but this one was "
                            "trained without condition channels (model.condition empty): use conditioning 'blend' "
                            "or retrain stage 1 with olsd_ros/configs/structure_kitti_cond.yaml")
        return mode

    def latent_conditioning(self, mode: str) -> str:
        """The stage-2 conditioning `mode` resolves to: blend for a latent model without scan condition."""
        if not self.latent.conditional:
            return "blend"
        return AUTO_CONDITIONING["latent"] if mode == "auto" else mode

    def _generator(self, seed: int) -> torch.Generator:
        return torch.Generator(device=self.device).manual_seed(seed)

    # ---- stages --------------------------------------------------------------------------------
    def _decode(self, graphs: OctreeGraphs, z: torch.Tensor,
                evidence: bool = False) -> tuple[torch.Tensor, torch.Tensor | None]:
        """(grids uint8 [S, X, Y, Z], the decoder's evidence uint8 [S, X, Y, Z, 2] or None unless `evidence`)."""
        decoded = self.vae.decode(z, graphs, known_depth=LATENT_DEPTH)
        shape = (graphs.octree.batch_size, *self.spec.grid)
        return self.vae.to_grid(decoded, shape), self.vae.to_evidence(decoded, shape) if evidence else None

    def _run(self, state: np.ndarray | None, known_grid: np.ndarray | None, opts: SamplingOptions,
             timer: _Timer, features: np.ndarray | None = None, fine: np.ndarray | None = None,
             cells: np.ndarray | None = None,
             evidence: bool = False) -> tuple[torch.Tensor, torch.Tensor | None, torch.Tensor]:
        """(grids uint8 [S, X, Y, Z], their decoder evidence or None (_decode), split grids bool [S, 32, 32, 16])
        given a coarse tri-state (None: nothing known), a known semantic grid for the latent blending (None: no
        semantics known) and the scan features float32 [K, 32, 32, 16] of a learned conditioning; fine: the
        scan's fine tri-state (for opts.min_seen); cells: the stage-2 scan condition float32 [K2, 32, 32, 16]
        (None: none)."""
        gen = self._generator(opts.seed)
        mode = self.conditioning(opts.conditioning)
        with timer("structure"):
            if state is None and features is None:
                split = self.structure.generate(opts.num_samples, opts.structure_steps, gen)
            else:
                x_ref = mask = cond = None
                if mode in ("blend", "both") and state is not None:
                    x_ref, mask = condition_from_state(state, opts.mask_mode)
                if mode in ("learned", "both") and features is not None:
                    cond = torch.from_numpy(features)[None]
                split = self.structure.complete(x_ref, mask, opts.structure_steps, opts.repaint, gen,
                                                batch=opts.num_samples, cond=cond, guidance=opts.guidance)
                if state is not None:  # a cell holding a hit is occupied, whatever the model says
                    split = split | torch.from_numpy(state == carving.OCCUPIED).to(split.device)
        tri = state if state is not None and opts.mask_mode == "tristate" else None
        return (*self._semantics(split, known_grid, tri, opts, timer, gen, fine, cells, evidence), split)

    def _semantics(self, split: torch.Tensor, known_grid: np.ndarray | None, coarse_state: np.ndarray | None,
                   opts: SamplingOptions, timer: _Timer, gen: torch.Generator,
                   fine: np.ndarray | None = None, cells: np.ndarray | None = None,
                   evidence: bool = False) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Stage 2 and decoding on split grids bool [S, 32, 32, 16] -> uint8 grids [S, X, Y, Z] and their
        evidence (_decode); stage 2 takes the scan condition `cells` and / or blends known_grid's latents as
        `opts.conditioning` says."""
        s = split.shape[0]
        mode = self.latent_conditioning(opts.conditioning)
        cond = None
        if cells is not None and mode in ("learned", "both"):
            cond = torch.from_numpy(cells)[None].expand(s, -1, -1, -1, -1)
        with timer("graph"):
            graphs = latent_graphs(split.to(self.device), self.vae.cfg.full_depth, self.vae.cfg.cross_depth)
        with timer("latent"):
            if known_grid is None or mode == "learned":
                z = self.latent.generate(graphs, opts.latent_steps, gen, cells=cond)
            else:
                grid = torch.from_numpy(known_grid).to(self.device)[None].expand(s, -1, -1, -1).contiguous()
                state = None if coarse_state is None else torch.from_numpy(coarse_state)[None].expand(s, -1, -1, -1)
                seen = None if fine is None else seen_share(torch.from_numpy(fine)[None], self.spec.coarse_factor)
                x_ref, mask = known_latents(self.vae, grid, graphs, state, seen, opts.min_seen)
                z = self.latent.complete(graphs, x_ref, mask, opts.latent_steps, opts.repaint, gen, cells=cond)
        with timer("decode"), torch.no_grad():
            return self._decode(graphs, z, evidence)

    def _finish(self, grids: torch.Tensor, split: torch.Tensor, observed: np.ndarray, timer: _Timer,
                notes: list[str], t0: float) -> Completion:
        uncertainty = None
        if grids.shape[0] > 1:
            _, disagree = _majority(grids, self.spec.num_classes)
            uncertainty = disagree.cpu().numpy()
        timer.ms["total"] = (time.perf_counter() - t0) * 1e3
        return Completion(grids[0].cpu().numpy(), observed, split[0].cpu().numpy(), dict(timer.ms), uncertainty,
                          notes)

    def _resolve_steps(self, opts: SamplingOptions, notes: list[str],
                       defaults: tuple[int, int] | None = None) -> SamplingOptions:
        """opts with 0 steps replaced by the model dir's default (`defaults`, else the completion default) and a
        note saying so."""
        if opts.structure_steps and opts.latent_steps:
            return opts
        defaults = defaults or self.default_steps
        steps = (opts.structure_steps or defaults[0], opts.latent_steps or defaults[1])
        notes.append(f"DDIM steps {steps[0]} + {steps[1]} (the model dir's default)")
        return replace(opts, structure_steps=steps[0], latent_steps=steps[1])

    # ---- public API ----------------------------------------------------------------------------
    @torch.no_grad()
    def complete(self, points: np.ndarray, labels: np.ndarray | None = None, opts: SamplingOptions = DEFAULT_OPTIONS,
                 *, max_range: float = 80.0, keep_observed: bool = True, structure: np.ndarray | None = None,
                 segment: bool = True, refine: bool = True, evidence: bool = False) -> Completion:
        """Complete a scan: points float [N, >=3] (sensor frame, m), labels uint8 [N] learning ids or None.

        opts: how to sample (SamplingOptions). Stage 1 is conditioned on the scan's coarse evidence and / or
        blended with its coarse cells (`opts.conditioning`: auto, learned, blend, both; `opts.guidance` != 1:
        classifier-free guidance of a learned conditioning). With labels, the labeled voxels are encoded by the
        VAE and anchor the latents at observed nodes (stage 2 blending); without, the segmentation front end
        (`segment/`, if the model dir has one and `segment`) labels the hit voxels first and those labels take
        the same path. A scan-conditioned stage 2 takes each node's scan evidence and hit class shares instead
        (`conditioning` learned, the auto default: the sparse encoding of a cell's few hits is no anchor) or as
        well (both). keep_observed (the default; off only for ablations) applies the observation to the decoded
        grids: every hit voxel occupied (with its label where known, else a class the prediction gives nearby),
        every voxel carved by the scan's rays (mask_mode tristate) empty; with the model dir's front_end_fill
        (models_dir.front_end_fill; a front end that labeled the hits) the voxels still empty and not carved that
        the front end's own completion occupies take its class; then the refinement head (`refine/`, if
        the model dir has one and `refine`) re-labels the voxels not carved, seeing the scan's fine tri-state, and
        the observation holds for its output too. min_seen (blending): a non-empty
        cell's latent is pinned to its encoded hits only when the scan saw at least this share of its voxels
        (else stage 2 completes it). A scan with no point inside the volume degrades to generation (and says so
        in `notes`).
        structure: bool [32, 32, 16] a given coarse occupancy (e.g. the ground truth's, the paper's semantic
        completion protocol) replaces stage 1. evidence: also return the decoder's evidence (`Completion.evidence`;
        always computed for a refinement head that reads it).
        """
        t0, notes = time.perf_counter(), []
        opts = self._resolve_steps(opts, notes)
        conditioning, mode = opts.conditioning, self.conditioning(opts.conditioning)
        if conditioning == "auto" and mode == "blend":
            notes.append("structure model not scan-conditioned: stage 1 blends the scan's coarse cells")
        if conditioning != "blend" and not self.latent.conditional:
            notes.append("latent model not scan-conditioned: stage 2 blends the latents of the labeled hits")
        timer = _Timer(self.device)
        with timer("voxelize"):
            pts, labels = self._points(points, labels, max_range, notes)
            hits = vz.occupancy(pts, self.spec)
            if labels is None:
                observed = hits.astype(np.uint8) * IGNORE
            else:
                observed = vz.semantic_grid(pts, labels, self.spec)
        with timer("carve"):
            learned = mode in ("learned", "both")
            latent_cond = self.latent_conditioning(conditioning) in ("learned", "both")
            tristate, featured = opts.mask_mode == "tristate", learned or latent_cond
            carved = fine = None
            if tristate or featured:  # one range image: the applied carving and the features' (FEATURE_REACH)
                fine, fine_features = carving.fine_tri_states(pts, self.spec, max_range, (1, FEATURE_REACH), hits,
                                                              self.carving_margin)
                carved = carving.coarse_tri_state(fine_features, self.spec)
            if tristate:
                state = carved
            else:  # hits only: nothing carved is applied
                fine = np.where(observed > 0, carving.OCCUPIED, carving.UNKNOWN).astype(np.uint8)
                state = carving.coarse_tri_state(fine, self.spec)
            features = scan_features(pts, self.spec, max_range, carved) if featured else None
        if not (observed > 0).any():
            notes.append("empty scan: no point inside the scene volume, generated unconditionally")
            grids, _, split = self._run(None, None, opts, timer)
            return self._finish(grids, split, observed, timer, notes, t0)
        front = filled = None  # the front end's own completion, which fills the decoded one (front_end_fill)
        if labels is None and segment and self.segmenter is not None:
            with timer("segment"):
                if self.front_end_fill:
                    observed, front = self.segmenter.label_and_complete(observed > 0)
                else:
                    observed = self.segmenter.label_hits(observed > 0)
            notes.append("hit voxels labeled by the segmentation front end (the scan has no labels)")
        known = observed if ((observed > 0) & (observed != IGNORE)).any() else None
        with timer("carve"):
            cells = cell_condition(features, known, self.spec) if latent_cond else None
        refine = refine and self.refiner is not None
        evidence = evidence or (refine and self.refiner.head.evidence > 0)
        if structure is None:
            grids, decoded, split = self._run(state, known, opts, timer, features if learned else None, fine, cells,
                                              evidence)
        else:
            split = torch.from_numpy(self._checked_structure(structure))[None].expand(opts.num_samples, -1, -1, -1)
            grids, decoded = self._semantics(split, known, None, opts, timer, self._generator(opts.seed), fine,
                                             cells, evidence)
        if keep_observed:
            with timer("observe"):
                grids = enforce_observation(grids, fine, known)
                if front is not None:
                    grids, mask = fill_unseen(grids, fine, front)
                    filled = mask[0].cpu().numpy()
            if refine:
                with timer("refine"):
                    grids = self.refiner.apply(grids, fine, decoded)
                    if structure is not None:  # a given structure bounds the output (the hits aside)
                        inside = torch.from_numpy(vz.cell_voxels(structure, self.spec)).to(grids.device)
                        grids = torch.where(inside, grids, 0)
                    if structure is not None or labels is not None:  # the scan's own labels stay on its hits
                        grids = enforce_observation(grids, fine, known if labels is not None else None)
        result = self._finish(grids, split, observed, timer, notes, t0)
        result.visibility = fine
        result.evidence = None if decoded is None else decoded[0].cpu().numpy()
        result.filled = filled
        return result

    @torch.no_grad()
    def generate(self, seed: int = 0, structure_steps: int = 0, latent_steps: int = 0,
                 num_samples: int = 1, structure: np.ndarray | None = None) -> Completion:
        """An unconditional scene (steps 0: the model dir's generation default, `generation_steps`); with
        `structure` (bool [cx, cy, cz] coarse cells, e.g. a real scene's) stage 1 is skipped and stage 2 fills
        those cells from nothing."""
        t0, timer, notes = time.perf_counter(), _Timer(self.device), []
        opts = self._resolve_steps(SamplingOptions(structure_steps, latent_steps, seed=seed, num_samples=num_samples),
                                   notes, self.generation_steps)
        if structure is None:
            grids, _, split = self._run(None, None, opts, timer)
        else:
            split = torch.from_numpy(self._checked_structure(structure)).to(self.device)
            split = split[None].expand(num_samples, -1, -1, -1).contiguous()
            notes.append("stage 1 skipped: the given coarse structure")
            grids, _ = self._semantics(split, None, None, opts, timer, self._generator(seed))
        return self._finish(grids, split, np.zeros(self.spec.grid, dtype=np.uint8), timer, notes, t0)

    @torch.no_grad()
    def extend(self, scene: np.ndarray, shift: int, seed: int = 0, structure_steps: int = 10,
               latent_steps: int = 10, repaint: RePaint | None = None, num_samples: int = 1) -> Completion:
        """Outpaint: move scene uint8 [X, Y, Z] (learning ids) by `shift` voxels towards -x, keep the part that
        stays inside (known exactly, occupied and empty alike) and synthesize the new strip at +x."""
        scene = np.asarray(scene)
        if scene.shape != self.spec.grid:
            raise DataFormatError(f"scene: expected a {self.spec.grid} grid, got {scene.shape}")
        step = self.spec.coarse_factor[0]
        if not 0 < shift < self.spec.grid[0] or shift % step:
            raise DataFormatError(f"shift must be a multiple of {step} voxels (one coarse cell) "
                                  f"in 1..{self.spec.grid[0] - 1}, got {shift}")
        t0, timer = time.perf_counter(), _Timer(self.device)
        known = np.zeros_like(scene)
        known[: scene.shape[0] - shift] = scene[shift:]
        occ = vz.grid_structure(known, self.spec)
        cells = shift // step
        state = np.where(occ, carving.OCCUPIED, carving.FREE).astype(np.uint8)
        state[self.spec.coarse[0] - cells:] = carving.UNKNOWN
        notes = [f"shifted by {shift} voxels along x"]
        opts = self._resolve_steps(SamplingOptions(structure_steps, latent_steps, "tristate", repaint, seed,
                                                   num_samples, conditioning="blend"), notes)
        grids, _, split = self._run(state, known, opts, timer)
        fine = np.where(known == 0, carving.FREE, np.where(known == IGNORE, carving.UNKNOWN, carving.OCCUPIED))
        fine = fine.astype(np.uint8)
        fine[scene.shape[0] - shift:] = carving.UNKNOWN
        grids = enforce_observation(grids, fine, known)
        result = self._finish(grids, split, known, timer, notes, t0)
        result.visibility = fine
        return result

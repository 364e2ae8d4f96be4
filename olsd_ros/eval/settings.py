"""The settings of one `olsd eval` run (method, model, sampling options, input and output)."""

from __future__ import annotations

from dataclasses import dataclass, field

from olsd_ros.eval.sources import SourceOptions
from olsd_ros.models_dir import COMPLETION_CONDITIONING, COMPLETION_MASK_MODE, COMPLETION_MIN_SEEN, COMPLETION_STEPS


@dataclass(frozen=True)
class EvalSettings:
    """One evaluation run; `preset` is the scene of the scan baseline (olsd takes its model's)."""

    input: str
    out: str
    method: str = "olsd"
    model: str | None = None
    preset: str = "kitti"
    structure_steps: int = COMPLETION_STEPS
    latent_steps: int = COMPLETION_STEPS
    mask_mode: str = COMPLETION_MASK_MODE
    conditioning: str = COMPLETION_CONDITIONING
    guidance: float = 1.0
    segment: bool = True
    refine: bool = True
    min_seen: float = COMPLETION_MIN_SEEN
    use_labels: bool = False
    keep_observed: bool = True
    structure: str = "predicted"
    seed: int = 0
    num_samples: int = 1
    max_range: float = 80.0
    min_range: float = 0.0
    device: str = "auto"
    frames: int | None = None
    png_every: int = 5
    resume: bool = False
    overwrite: bool = False
    source: SourceOptions = field(default_factory=SourceOptions)

    @property
    def semantic(self) -> bool:
        """Whether the predictions carry classes (all but the label-less scan baseline)."""
        return self.method != "scan" or self.use_labels

"""Where shipped models live: `models/<scene>/` in the source tree or share/olsd_ros/models/ when installed."""

from __future__ import annotations

import sys
from pathlib import Path

from olsd_ros.errors import OlsdError

STAGES = ("vae", "structure", "latent")

COMPLETION_STEPS = 0
"""DDIM steps per stage of the completion setting (node, `olsd eval`, `olsd complete`): 0 = the model dir's
measured default, `defaults.yaml` beside its stages (`default_steps`), else FALLBACK_STEPS. The kitti models'
is 1 + 1: both conditional stages predict x0 and their one-step estimate is the completion (6 held-out frames:
1 + 1 IoU / mIoU 58.0 / 13.9 in 0.89 s, 3 + 3 58.7 / 14.9 in 1.36 s; the bench's steps sweep has what each
further step buys); the indoor models' is 3 + 3 (their stage 2 predicts noise: 52.8 at 1 + 1, 58.2 at 3 + 3)."""
FALLBACK_STEPS = 1
GENERATION_FALLBACK_STEPS = 10
"""DDIM steps per stage of unconditional generation (`olsd generate`, the bench) where defaults.yaml names none
(generation_structure_steps, generation_latent_steps). A scene drawn from noise needs several steps: the one-step
x0 estimate of pure noise is the prior's mean, not a scene (kitti: class-share TV 0.61 at 1 + 1, 0.19 at 10 + 10)."""
DEFAULTS_FILE = "defaults.yaml"
SHARED_STAGES_FILE = "stages.yaml"
"""A model dir may take some stages from another one: `stages.yaml` beside its own stages maps a stage name to
that stage's folder, relative to the model dir (e.g. vae: ../kitti/vae), instead of a copy."""
MASK_MODES = ("occupied", "tristate")
COMPLETION_MASK_MODE = "tristate"
"""What the scan pins in the shipped setting: hit voxels and ray-carved free voxels (projective carving,
grid/carving.py; the first benchmark: held-out IoU 0.40 vs 0.30 with hits only; docs/benchmark.md)."""

CONDITIONING_MODES = ("auto", "learned", "blend", "both")
"""How the stages use the scan: `learned` (a scan-conditioned model takes the scan's evidence as input: coarse
cells in stage 1, nodes in stage 2), `blend` (the paper's training-free blending of the known cells / latents),
`both`; `auto`: each stage's measured default (AUTO_CONDITIONING) where its model is scan-conditioned, else blend.
A stage whose model is not scan-conditioned blends in every mode but `learned` of stage 1, which is refused."""
AUTO_CONDITIONING = {"structure": "learned", "latent": "learned"}
COMPLETION_CONDITIONING = "auto"
COMPLETION_MIN_SEEN = 0.0
"""Share of a non-empty coarse cell's voxels the scan must have seen (hit or carved) for stage 2 to pin its latent
to the encoding of its hits; below it, stage 2 completes the cell (and the hits stay pinned voxel by voxel)."""


def shipped_models_root() -> Path:
    """The `models/` folder: beside the package in a source checkout, else under the install prefix."""
    source = Path(__file__).resolve().parents[1] / "models"
    if source.is_dir():
        return source
    return Path(sys.prefix) / "share" / "olsd_ros" / "models"


def default_model_dir(scene: str) -> Path:
    return shipped_models_root() / scene


def _shared_stages(model_dir: Path) -> dict[str, Path]:
    """stage -> folder of the stages `model_dir/stages.yaml` takes from another model dir ({} without the file);
    OlsdError on a malformed file."""
    import yaml

    path = model_dir / SHARED_STAGES_FILE
    if not path.is_file():
        return {}
    try:
        entries = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise OlsdError(f"{path}: not valid YAML ({exc})") from None
    if not isinstance(entries, dict) or not all(isinstance(v, str) for v in entries.values()):
        raise OlsdError(f"{path}: needs `stage: folder` lines (a folder relative to {model_dir}), got {entries!r}")
    return {str(k): model_dir / v for k, v in entries.items()}


def stage_path(model_dir: str | Path, stage: str) -> Path:
    """The folder of `stage` of a pipeline model dir: `model_dir/stage`, or the folder stages.yaml names for it
    (which must hold config.yaml); OlsdError where both exist or the named folder has no config."""
    model_dir = Path(model_dir)
    own, shared = model_dir / stage, _shared_stages(model_dir).get(stage)
    if shared is None:
        return own
    if (own / "config.yaml").is_file():
        raise OlsdError(f"{model_dir}: stage {stage} is both in {own} and named in {SHARED_STAGES_FILE} "
                        f"({shared}); remove one of the two")
    if not (shared / "config.yaml").is_file():
        raise OlsdError(f"{model_dir / SHARED_STAGES_FILE}: stage {stage} names {shared}, which holds no "
                        "config.yaml; fix the path (relative to the model dir) or put the stage there")
    return shared


def check_model_dir(model_dir: str | Path) -> Path:
    """The model dir if it holds every stage (`<stage>/config.yaml`, its own or named in stages.yaml); OlsdError
    naming what is missing."""
    model_dir = Path(model_dir)
    missing = [s for s in STAGES if not (stage_path(model_dir, s) / "config.yaml").is_file()]
    if missing:
        absent = (f" (missing {', '.join(str(stage_path(model_dir, s) / 'config.yaml') for s in missing)})"
                  if model_dir.is_dir() else " (the directory does not exist)")
        raise OlsdError(
            f"model dir {model_dir} lacks the stage(s) {', '.join(missing)}{absent} (each needs <stage>/config.yaml "
            f"and weights): train them with `olsd train <stage> --config ...` or point model_dir at trained models"
        )
    return model_dir


def stage_dir(path: str | Path, stage: str) -> Path:
    """The stage directory of `stage` given either that directory or a pipeline model dir holding `stage/` or
    naming it in stages.yaml (e.g. models/kitti -> models/kitti/vae); `path` itself when neither holds a config
    (the loader names it)."""
    path = Path(path)
    if (path / "config.yaml").is_file():
        return path
    inner = stage_path(path, stage)
    return inner if (inner / "config.yaml").is_file() else path


def _defaults(model_dir: str | Path) -> tuple[Path, dict | None]:
    """The model dir's `defaults.yaml` and its mapping (None when there is no such file)."""
    import yaml

    path = Path(model_dir) / DEFAULTS_FILE
    if not path.is_file():
        return path, None
    try:
        values = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise OlsdError(f"{path}: not YAML ({exc})") from None
    if not isinstance(values, dict):
        raise OlsdError(f"{path}: must be a mapping (structure_steps, latent_steps, generation_structure_steps, "
                       "generation_latent_steps, carving_margin, front_end_fill, decoder_bf16)")
    return path, values


def _steps(model_dir: str | Path, keys: tuple[str, str], fallback: int) -> tuple[int, int]:
    path, values = _defaults(model_dir)
    if values is None or not any(k in values for k in keys):
        return fallback, fallback
    try:
        steps = int(values[keys[0]]), int(values[keys[1]])
    except (KeyError, TypeError, ValueError) as exc:
        raise OlsdError(f"{path}: needs integer {keys[0]} and {keys[1]} ({exc})") from None
    if min(steps) < 1:
        raise OlsdError(f"{path}: {keys[0]} and {keys[1]} must be >= 1, got {steps}")
    return steps


def default_steps(model_dir: str | Path) -> tuple[int, int]:
    """(structure, latent) DDIM steps the model dir ships as its measured completion default (`defaults.yaml`:
    structure_steps, latent_steps), else FALLBACK_STEPS each; OlsdError on a malformed file."""
    return _steps(model_dir, ("structure_steps", "latent_steps"), FALLBACK_STEPS)


def generation_steps(model_dir: str | Path) -> tuple[int, int]:
    """(structure, latent) DDIM steps of unconditional generation (`defaults.yaml`: generation_structure_steps,
    generation_latent_steps), else GENERATION_FALLBACK_STEPS each; OlsdError on a malformed file."""
    return _steps(model_dir, ("generation_structure_steps", "generation_latent_steps"), GENERATION_FALLBACK_STEPS)


def carving_margin(model_dir: str | Path) -> str:
    """How the model dir's pipeline carves a scan (grid.carving.MARGINS): `carving_margin` of its defaults.yaml,
    else "voxel". Its scan-conditioned stages were trained on that carving (models/ring32: "grazing", for a
    sensor mounted low over uneven ground); OlsdError naming the file on an unknown rule."""
    from olsd_ros.grid.carving import MARGINS

    path, values = _defaults(model_dir)
    margin = "voxel" if values is None else values.get("carving_margin", "voxel")
    if margin not in MARGINS:
        raise OlsdError(f"{path}: carving_margin {margin!r} is not one of {', '.join(MARGINS)}")
    return margin


def front_end_fill(model_dir: str | Path) -> bool:
    """Whether the model dir's pipeline fills the decoded completion with the segmentation front end's own
    completion (`front_end_fill` of its defaults.yaml, default false): before the refinement head, every voxel
    that is empty, not carved and that the front end (an LMSCNet) predicts occupied takes the front end's class,
    and the head, trained on such inputs, decides. OlsdError naming the file when it is not a boolean."""
    path, values = _defaults(model_dir)
    fill = False if values is None else values.get("front_end_fill", False)
    if not isinstance(fill, bool):
        raise OlsdError(f"{path}: front_end_fill must be true or false, got {fill!r}")
    return fill


def decoder_bf16(model_dir: str | Path) -> bool:
    """Whether the model dir's VAE runs its patch decoder in bfloat16 (`decoder_bf16` of its defaults.yaml,
    default false; applied only where the device supports bf16 natively: GraphVAE.use_bf16_decoding; elsewhere
    float32 decodes nearly the same grid: kitti's held-out reconstruction differs by 0.0003 IoU). OlsdError naming
    the file when it is not a boolean."""
    path, values = _defaults(model_dir)
    low = False if values is None else values.get("decoder_bf16", False)
    if not isinstance(low, bool):
        raise OlsdError(f"{path}: decoder_bf16 must be true or false, got {low!r}")
    return low

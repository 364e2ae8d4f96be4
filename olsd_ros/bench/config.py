"""`olsd bench` configs: which models, held-out data, settings and baselines the benchmark runs.

A YAML file (olsd_ros/configs/bench.yaml) with `settings` (named olsd sampling settings), `scenes` (per scene:
the model dir, its held-out data and generation references) and `real` (a SemanticKITTI sequence without voxel
ground truth, scored against accumulated labeled scans) and `truth_check` (held-out synthetic sequences scored
both against their voxel truth and against truth accumulated as for the real sequence: how far the accumulated
truth is from the truth). Relative paths are resolved against `root` (the
folder `olsd bench` runs in). Every path is checked before anything runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import yaml

from olsd_ros.errors import OlsdError
from olsd_ros.models_dir import stage_path
from olsd_ros.spec import get_spec


class BenchConfigError(OlsdError):
    """The benchmark config is malformed or names a model / data folder that is not there."""


@dataclass(frozen=True)
class Setting:
    """DDIM steps of the two stages."""

    structure_steps: int
    latent_steps: int


@dataclass(frozen=True)
class Generation:
    """Unconditional scenes vs `reference` held-out scenes; `floor` are other real scenes (real vs real); `steps`:
    the (structure, latent) DDIM steps to generate with, one row each (0: the model dir's generation default)."""

    samples: int = 8
    floor_root: str | None = None
    floor_sequences: tuple[str, ...] = ()
    floor_count: int = 8
    steps: tuple[tuple[int, int], ...] = ((0, 0),)


@dataclass(frozen=True)
class Scene:
    name: str
    models: str                     # pipeline model dir (vae/, structure/, latent/); lmscnet/ inside (or named in
                                    # its stages.yaml) if trained
    data: str                       # held-out root with sequences/NN/{velodyne,labels,voxels}
    sequences: tuple[str, ...]
    frames: int | None = None       # GT frames per sequence (None: all)
    generation: Generation = field(default_factory=Generation)

    @property
    def lmscnet(self) -> str:
        return str(stage_path(self.models, "lmscnet"))


@dataclass(frozen=True)
class RealSequence:
    """Scored against the labeled scans i-K..i+K for each K of `accumulate`; the first K is the headline group
    ("real"), the others are groups "real, accumulate K"."""

    scene: str                      # which scene's models score it
    sequence: str
    accumulate: tuple[int, ...] = (2,)


@dataclass(frozen=True)
class TruthCheck:
    """Held-out synthetic sequences of `scene`'s preset (with labeled scans, poses and voxel truth), scored by the
    default olsd row, the scan alone and the baseline against the voxel truth and against each accumulated truth."""

    scene: str
    data: str
    sequences: tuple[str, ...]
    accumulate: tuple[int, ...] = (2,)
    frames: int | None = None       # scans per sequence scored against accumulated truth (None: all)


@dataclass(frozen=True)
class BenchConfig:
    settings: dict[str, Setting]
    default: str                    # the name of the shipped default setting
    quality: str
    steps_sweep: tuple[int, ...]
    sweep_frames: int               # GT frames per sequence in the steps and samples sweeps
    scenes: tuple[Scene, ...]
    real: RealSequence | None
    truth_check: TruthCheck | None = None
    samples_sweep: tuple[int, ...] = ()  # completions drawn per scan (the node's num_samples: uncertainty's cost)
    seed: int = 0
    threads: int = 2                # torch threads of each evaluation job (the cores of the machine)

    def scene(self, name: str) -> Scene:
        for s in self.scenes:
            if s.name == name:
                return s
        raise BenchConfigError(f"no scene {name!r} in the bench config; it has {[s.name for s in self.scenes]}")


def _take(cls: type, values: Any, where: str, **override: Any) -> Any:
    if not isinstance(values, dict):
        raise BenchConfigError(f"{where}: expected a mapping, got {type(values).__name__}")
    known = {f.name for f in fields(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise BenchConfigError(f"{where}: unknown key(s) {unknown}; known: {sorted(known)}")
    try:
        return cls(**{**values, **override})
    except TypeError as exc:
        raise BenchConfigError(f"{where}: {exc}") from None


def _resolve(path: str | None, root: Path) -> str | None:
    return None if path is None else str((root / path).resolve())


def _steps_pairs(raw: dict, scene: str) -> tuple[tuple[int, int], ...]:
    pairs = raw.get("steps", [[0, 0]])
    try:
        out = tuple((int(a), int(b)) for a, b in pairs)
    except (TypeError, ValueError):
        out = ()
    if not out or min(min(p) for p in out) < 0:
        raise BenchConfigError(f"scenes.{scene}.generation.steps: a list of [structure, latent] DDIM steps >= 0 "
                               f"(0: the model dir's generation default), got {pairs!r}")
    return out


def _scene(name: str, raw: Any, root: Path) -> Scene:
    get_spec(name)
    gen_raw = raw.get("generation", {}) if isinstance(raw, dict) else {}
    gen = _take(Generation, gen_raw, f"scenes.{name}.generation",
                floor_root=_resolve(gen_raw.get("floor_root"), root),
                floor_sequences=tuple(gen_raw.get("floor_sequences", ())), steps=_steps_pairs(gen_raw, name))
    scene = _take(Scene, raw, f"scenes.{name}", name=name, models=_resolve(raw.get("models"), root),
                  data=_resolve(raw.get("data"), root), sequences=tuple(raw.get("sequences", ())), generation=gen)
    if not scene.sequences:
        raise BenchConfigError(f"scenes.{name}.sequences: list the held-out sequences to score")
    return scene


def _windows(raw: Any, where: str) -> tuple[int, ...]:
    """`accumulate` of a real / truth_check mapping: one K or a list of them, each an int >= 0."""
    value = raw.get("accumulate", 2) if isinstance(raw, dict) else 2
    ks = tuple(value) if isinstance(value, list) else (value,)
    if not ks or not all(isinstance(k, int) and not isinstance(k, bool) and k >= 0 for k in ks):
        raise BenchConfigError(f"{where}.accumulate: expected K or a list of K (ints >= 0), got {value!r}")
    return ks


def load_bench_config(path: str | Path, root: str | Path = ".") -> BenchConfig:
    """Parse and check the YAML at `path` (relative data paths against `root`)."""
    path, root = Path(path), Path(root)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise BenchConfigError(f"{path}: no such bench config (the shipped one: olsd_ros/configs/bench.yaml)") from None
    except yaml.YAMLError as exc:
        raise BenchConfigError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(raw, dict):
        raise BenchConfigError(f"{path}: expected a mapping at the top level")
    settings = {k: _take(Setting, v, f"settings.{k}") for k, v in raw.get("settings", {}).items()}
    scenes = tuple(_scene(k, v, root) for k, v in raw.get("scenes", {}).items())
    real, check = raw.get("real"), raw.get("truth_check")
    real = None if real is None else _take(RealSequence, real, "real", sequence=_resolve(real.get("sequence"), root),
                                           accumulate=_windows(real, "real"))
    check = None if check is None else _take(TruthCheck, check, "truth_check", data=_resolve(check.get("data"), root),
                                             sequences=tuple(check.get("sequences", ())),
                                             accumulate=_windows(check, "truth_check"))
    rest = {k: v for k, v in raw.items() if k not in ("settings", "scenes", "real", "truth_check")}
    cfg = _take(BenchConfig, rest, str(path), settings=settings, scenes=scenes, real=real, truth_check=check,
                steps_sweep=tuple(rest.get("steps_sweep", ())), samples_sweep=tuple(rest.get("samples_sweep", ())))
    for name in (cfg.default, cfg.quality):
        if name not in cfg.settings:
            raise BenchConfigError(f"{path}: setting {name!r} is not defined in `settings` ({sorted(cfg.settings)})")
    return cfg


def with_models(cfg: BenchConfig, overrides: list[str]) -> BenchConfig:
    """cfg with the model dir of each scene named in `overrides` ("SCENE=DIR", e.g. a candidate pipeline dir)
    replaced."""
    dirs: dict[str, str] = {}
    for item in overrides:
        name, sep, path = item.partition("=")
        if not sep or not name or not path:
            raise BenchConfigError(f"--models {item!r}: expected SCENE=DIR, e.g. kitti=runs/candidate")
        cfg.scene(name)  # names the scenes the config has if it is not one
        dirs[name] = path
    return replace(cfg, scenes=tuple(replace(s, models=dirs.get(s.name, s.models)) for s in cfg.scenes))


def check_paths(cfg: BenchConfig, scenes: tuple[str, ...]) -> list[str]:
    """Raise BenchConfigError naming every missing model or data folder of the chosen scenes; return notes on
    optional parts that are absent (a scene without a trained lmscnet/ is benchmarked without that baseline)."""
    missing, notes = [], []
    for s in (cfg.scene(n) for n in scenes):
        for stage in ("vae", "structure", "latent"):
            if not (stage_path(s.models, stage) / "config.yaml").is_file():
                missing.append(f"{s.name}: model stage {stage_path(s.models, stage)} (train it: olsd train {stage})")
        for seq in s.sequences:
            if not (Path(s.data) / "sequences" / seq / "voxels").is_dir():
                missing.append(f"{s.name}: held-out sequence {Path(s.data) / 'sequences' / seq} with voxels/ "
                               f"(make it: olsd synth --preset {s.name} ...)")
        if s.generation.floor_root is not None:
            for seq in s.generation.floor_sequences:
                if not (Path(s.generation.floor_root) / "sequences" / seq / "voxels").is_dir():
                    missing.append(f"{s.name}: generation floor sequence {s.generation.floor_root}/sequences/{seq}")
        if not (Path(s.lmscnet) / "config.yaml").is_file():
            notes.append(f"{s.name}: no {s.lmscnet}; the lmscnet baseline is skipped (olsd train lmscnet)")
    if cfg.real is not None and cfg.real.scene in scenes and not (Path(cfg.real.sequence) / "velodyne").is_dir():
        missing.append(f"real: {cfg.real.sequence} has no velodyne/ folder")
    check = cfg.truth_check
    if check is not None and check.scene in scenes:
        for seq in check.sequences:
            folder = Path(check.data) / "sequences" / seq
            if not all((folder / sub).is_dir() for sub in ("velodyne", "labels", "voxels")):
                missing.append(f"truth_check: {folder} with velodyne/, labels/ and voxels/ (make it: olsd synth "
                               f"--preset {check.scene} ...)")
    if missing:
        raise BenchConfigError("the benchmark needs:\n  " + "\n  ".join(missing))
    return notes

"""The completion node's parameters: one table gives the defaults, the ROS descriptors and the validation.

`validate(name, value)` is pure (no ROS needed) and gives the reason a value is refused; the node calls it
from its on-set-parameters callback, so a bad value fails fast at start-up and is refused at runtime.
"""

from __future__ import annotations

import array
import math
from dataclasses import dataclass, fields
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

from olsd_ros.models_dir import (
    COMPLETION_CONDITIONING,
    COMPLETION_MASK_MODE,
    COMPLETION_STEPS,
    CONDITIONING_MODES,
    MASK_MODES,
)
from olsd_ros.spec import PRESETS

DEVICES = ("auto", "cpu", "cuda")
POSE_SOURCES = ("auto", "tf", "odom")
MAX_STEPS = 1000
MAX_SEED = 2**31 - 1


@dataclass(frozen=True)
class ParamSpec:
    """One parameter: default (its type is the parameter's type), description and constraints."""

    name: str
    default: Any
    description: str
    choices: tuple[str, ...] = ()
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    read_only: bool = False

    def constraint_text(self) -> str:
        """Human-readable constraints, for `ros2 param describe` and error messages."""
        if self.choices:
            return f"one of {', '.join(self.choices)}"
        if self.low is None:
            return ""
        low = f"> {self.low}" if self.low_open else f">= {self.low}"
        return f"{low} and <= {self.high}"


PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec("scene", "kitti", "scene preset: the grid, voxel size and taxonomy of the models",
              choices=tuple(sorted(PRESETS)), read_only=True),
    ParamSpec("model_dir", "", "folder with the trained stages vae/, structure/, latent/; "
              "empty = the shipped models of `scene`", read_only=True),
    ParamSpec("device", "auto", "torch device for inference; auto = cuda when available, else cpu",
              choices=DEVICES, read_only=True),
    ParamSpec("structure_steps", COMPLETION_STEPS, "diffusion steps of the structure (occupancy) stage; 0 = the "
              "model dir's measured default (its defaults.yaml: kitti 1, indoor 3)", low=0, high=MAX_STEPS),
    ParamSpec("latent_steps", COMPLETION_STEPS, "diffusion steps of the latent (semantics) stage; 0 = the model "
              "dir's measured default (kitti 1, indoor 3)", low=0, high=MAX_STEPS),
    ParamSpec("mask_mode", COMPLETION_MASK_MODE, "what the observation pins: occupied voxels only, or occupied + "
              "ray-carved free space (tristate)", choices=MASK_MODES),
    ParamSpec("conditioning", COMPLETION_CONDITIONING, "how both stages use the scan: learned (scan-conditioned "
              "models), blend (training-free blending of the known cells / latents), both; auto = each stage's "
              "measured default where its model is scan-conditioned, else blend", choices=CONDITIONING_MODES),
    ParamSpec("guidance", 1.0, "classifier-free guidance scale of a learned conditioning (1 = none; > 1 costs a "
              "second network call per step)", low=0.0, high=20.0),
    ParamSpec("segment", True, "without a label field: label the hit voxels with the model dir's segmentation "
              "front end (segment/) before completion"),
    ParamSpec("refine", True, "re-label the decoded completion with the model dir's refinement head (refine/), "
              "which sees the scan's fine hits and carved voxels"),
    ParamSpec("use_labels", True, "use the cloud's integer `label` field (raw ids of the scene taxonomy) "
              "when it has one"),
    ParamSpec("seed", 0, "random seed of the diffusion sampler (same scan + seed = same completion)",
              low=0, high=MAX_SEED),
    ParamSpec("max_range", 0.0, "drop points farther than this from the sensor (m); 0 = no limit",
              low=0.0, high=1000.0),
    ParamSpec("min_range", 0.0, "drop points nearer than this to the sensor (m): returns from the robot's own "
              "body, mast or cage, which would be pinned as occupied; 0 = keep all", low=0.0, high=100.0),
    ParamSpec("frame_id", "", "frame of the outputs; empty = the frame of the input cloud (a cloud naming "
              "another frame is then relabelled, with a warning)"),
    ParamSpec("publish_markers", True, "publish ~/semantic_markers (only while someone subscribes)"),
    ParamSpec("marker_rate_hz", 1.0, "most marker arrays per second (large CUBE_LISTs are slow to build and draw)",
              low=0.0, high=100.0, low_open=True),
    ParamSpec("publish_observed", False, "also publish ~/observed, the voxelized input"),
    ParamSpec("queue_size", 1, "scans waiting for inference; the oldest is dropped when full", low=1, high=16,
              read_only=True),
    ParamSpec("num_samples", 1, "completions sampled per scan; > 1 adds their per-voxel agreement as the "
              "`confidence` field of ~/completed_map and weighs the fusion by it (costs a pipeline run each)",
              low=1, high=8),
    ParamSpec("fuse", True, "merge each completion into ~/fused_map, a sliding-window map in odom_frame (needs "
              "poses: see pose_source)", read_only=True),
    ParamSpec("odom_frame", "odom", "fixed frame of the fused map", read_only=True),
    ParamSpec("pose_source", "auto", "where the sensor pose comes from: tf (odom_frame <- the cloud's frame), "
              "odom (nav_msgs/Odometry on ~/odom, header.frame_id = odom_frame, plus sensor_offset); auto = tf "
              "when tf2_ros is installed, else odom", choices=POSE_SOURCES, read_only=True),
    ParamSpec("sensor_offset", [0.0] * 6, "pose source odom: the cloud's frame in the odometry's child frame, "
              "[x, y, z (m), roll, pitch, yaw (rad)] (zeros: the odometry is of the sensor itself)", read_only=True),
    ParamSpec("fused_size_m", 128.0, "edge of the fused map's square window around the sensor (m)",
              low=10.0, high=1000.0, read_only=True),
    ParamSpec("fused_height_m", 8.0, "height of the fused map's window (m), from 2.6 m below the sensor",
              low=1.0, high=100.0, read_only=True),
    ParamSpec("fused_voxel", 0.2, "voxel edge of the fused map (m)", low=0.05, high=2.0, read_only=True),
    ParamSpec("fused_rate_hz", 1.0, "most ~/fused_map and ~/fused_markers messages per second",
              low=0.0, high=50.0, low_open=True),
)
SPECS: dict[str, ParamSpec] = {p.name: p for p in PARAMS}


@dataclass(frozen=True)
class Settings:
    """A consistent snapshot of all parameter values (the worker reads one per scan)."""

    scene: str
    model_dir: str
    device: str
    structure_steps: int
    latent_steps: int
    mask_mode: str
    conditioning: str
    guidance: float
    segment: bool
    refine: bool
    use_labels: bool
    seed: int
    max_range: float
    min_range: float
    frame_id: str
    publish_markers: bool
    marker_rate_hz: float
    publish_observed: bool
    queue_size: int
    num_samples: int
    fuse: bool
    odom_frame: str
    pose_source: str
    sensor_offset: tuple[float, ...]
    fused_size_m: float
    fused_height_m: float
    fused_voxel: float
    fused_rate_hz: float

    @classmethod
    def from_values(cls, values: dict[str, Any]) -> Settings:
        return cls(**{f.name: tuple(values[f.name]) if isinstance(SPECS[f.name].default, list) else values[f.name]
                      for f in fields(cls)})


DEFAULTS = Settings.from_values({p.name: p.default for p in PARAMS})


def _type_error(spec: ParamSpec, value: Any) -> str | None:
    expected = type(spec.default)
    if expected is list:  # a double array: rclpy gives a list or an array.array
        if not isinstance(value, (list, tuple, array.array)) or len(value) != len(spec.default) or not all(
                isinstance(v, float) and math.isfinite(v) for v in value):
            return f"{spec.name} must be {len(spec.default)} finite floats, got {value!r}"
        return None
    if type(value) is not expected:
        return f"{spec.name} must be a {expected.__name__}, got {value!r} ({type(value).__name__})"
    return None


def validate(name: str, value: Any) -> str | None:
    """None if `value` is valid for parameter `name`, else the reason it is not."""
    spec = SPECS.get(name)
    if spec is None:
        return None  # not ours (e.g. use_sim_time): leave it to whoever declared it
    reason = _type_error(spec, value)
    if reason:
        return reason
    if spec.choices and value not in spec.choices:
        return f"{name} must be {spec.constraint_text()}, got {value!r}"
    if spec.low is not None:
        too_low = value <= spec.low if spec.low_open else value < spec.low
        if (isinstance(value, float) and not math.isfinite(value)) or too_low or value > spec.high:
            return f"{name} must be {spec.constraint_text()}, got {value!r}"
    return None


def descriptor(spec: ParamSpec) -> ParameterDescriptor:
    """The ROS descriptor of `spec`: description, constraints text, numeric range, read-only flag."""
    desc = ParameterDescriptor(description=spec.description, additional_constraints=spec.constraint_text(),
                               read_only=spec.read_only)
    if spec.low is not None and isinstance(spec.default, int):
        desc.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=0)]
    elif spec.low is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high),
                                                        step=0.0)]
    return desc

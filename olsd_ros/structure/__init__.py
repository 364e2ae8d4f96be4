"""Stage 1, structure diffusion: a 3D CNN U-Net denoising the coarse split grid (values -1/+1), its training
task, scan conditions (occupied / tri-state masks) and the inference model (generation and completion)."""

from olsd_ros.structure.config import StructureConfig
from olsd_ros.structure.masks import MASK_MODES, condition_from_state, scan_condition
from olsd_ros.structure.model import StructureModel
from olsd_ros.structure.unet import StructureUNet

__all__ = ["MASK_MODES", "StructureConfig", "StructureModel", "StructureUNet", "condition_from_state",
           "scan_condition"]

"""The LMSCNet-style regression baseline (Roldao et al. 2020): a 2D U-Net over the bird's-eye view of the scan's
occupancy with the height as channels and a 3D segmentation head; its training task and harness predictor."""

from olsd_ros.lmscnet.config import LMSCNetConfig
from olsd_ros.lmscnet.model import LMSCNet, predict_labels, ssc_loss

__all__ = ["LMSCNet", "LMSCNetConfig", "predict_labels", "ssc_loss"]

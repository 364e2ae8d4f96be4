"""A light segmentation front end: labels the hit voxels of a geometry-only scan (semantic pseudo-labels), so the
completion pipeline's label path also works on unlabeled LiDAR input. The network is the LMSCNet baseline's BEV
U-Net + 3D height head, trained with cross-entropy at the scan's hit voxels only."""

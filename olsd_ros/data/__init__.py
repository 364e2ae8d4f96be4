"""Data I/O: SemanticKITTI files and sequences, PointCloud2 decoding, ROS 2 bags."""

# The stages this pipeline takes from models/kitti rather than a copy (paths relative to this folder): the VAE works
# on any grid of kitti's spec (256 x 256 x 32 voxels of 0.2 m, the 20 SemanticKITTI learning classes). Stage 2 is
# this dir's own (latent/: kitti's continued on the yards, which keeps the VAE's encoder), and so is the
# segmentation front end (segment/: the hit-voxel segmenter models/kitti shipped until the fourteenth stop, moved
# here unchanged when kitti's became the LMSCNet-style network). refine/'s upstream checksums name these weights.
vae: ../kitti/vae

# The stages this pipeline takes from models/kitti rather than a copy (paths relative to this folder): the VAE and
# the segmentation front end work on any grid of kitti's spec (256 x 256 x 32 voxels of 0.2 m, the 20
# SemanticKITTI learning classes). Stage 2 is this dir's own (latent/: kitti's continued on the yards, which keeps
# the VAE's encoder). refine/'s upstream checksums name these weights.
vae: ../kitti/vae
segment: ../kitti/segment

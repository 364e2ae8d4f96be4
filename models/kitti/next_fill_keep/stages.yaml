# A candidate, not shipped: next_fill with its head retrained so that the keep term pulls the fill's voxels toward
# empty where nothing is scored (refine_kitti_fill_keep.yaml, 1500 steps); the other stages are the shipped ones.
vae: ../vae
structure: ../structure
latent: ../latent
segment: ../next_lmscnet
lmscnet: ../next_lmscnet_more

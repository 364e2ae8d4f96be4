# A candidate, not shipped: the LMSCNet-style baseline's network (../segment, the same weights) as the
# segmentation front end, read at the scan's hits, and the head continued on this pipeline's completions
# (refine_kitti_lmsfe.yaml); the other stages are the shipped ones (model card).
vae: ../vae
structure: ../structure
latent: ../latent
segment: ../segment

# A candidate, not shipped: next_lmsfe (the LMSCNet-style baseline's network as the segmentation front end, ../segment: next_lmscnet then)
# with its completion filling the decoded one before the head (defaults.yaml: front_end_fill), and the head
# continued on those inputs (refine_kitti_fill.yaml); the other stages are the shipped ones (model card).
vae: ../vae
structure: ../structure
latent: ../latent
segment: ../segment
lmscnet: ../next_lmscnet_more  # the baseline this candidate is compared with (lmscnet_kitti_wide_more.yaml), for olsd bench --models

# A candidate, not shipped: as next_wide/, plus the front end continued on the mix (segment_kitti_mix.yaml) and the
# head continued on that pipeline's completions (twelfth stop, refine_kitti_fe.yaml; model card).
vae: ../next_vae
structure: ../structure
latent: ../latent

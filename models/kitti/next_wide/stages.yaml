# A candidate, not shipped: the VAE with the wider patch decoder (../next_vae) and the head continued on its
# completions (twelfth stop, refine_kitti_wide.yaml); the other stages are the shipped ones (model card).
vae: ../next_vae
structure: ../structure
latent: ../latent
segment: ../../ring32/segment  # the front end shipped until the fourteenth stop (moved there)

# A candidate, not shipped: stage 2 continued on the real-like and residential pairs, and the head continued on its
# completions (tenth stop); the other stages are the shipped ones of models/kitti (model card).
vae: ../vae
structure: ../structure
segment: ../../ring32/segment  # the front end shipped until the fourteenth stop (moved there)

# The DDIM steps per stage where steps are 0 (the node's and the CLI's default): the kitti models' measured 1 + 1
# (models/kitti/defaults.yaml); this stage 1 predicts x0 like kitti's. Not separately swept on the yards.
structure_steps: 1
latent_steps: 1

# How rays carve a scan (grid/carving.py MARGINS): the grazing margin, for a sensor mounted low over uneven ground
# (the voxel margin carves 15.8% of the held-out yards' occupied voxels, this one 1.1%; `olsd carving`). The head
# and stage 1 were trained on this carving (stage 1 first on the voxel margin's features, then continued on these).
carving_margin: grazing
# The DDIM steps per stage where steps are 0 (the node's and the CLI's default): the kitti models' measured 1 + 1
# (models/kitti/defaults.yaml); this stage 1 predicts x0 like kitti's. Not separately swept on the yards.
structure_steps: 1
latent_steps: 1

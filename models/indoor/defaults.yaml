# The measured default setting of these models (used where steps are 0: the node's and the CLI's default).
# Stage 2 is unconditional and predicts noise: 1 + 1 steps give 52.8 IoU, 3 + 3 58.2 (bench of 2026-12-15, 12
# held-out frames), below the scan alone (56.2) at 1 + 1 and above it at 3 + 3.
structure_steps: 3
latent_steps: 3
# Unconditional generation (`olsd generate`, the bench's generation rows): DDIM steps per stage against the 8
# ground-truth scenes of synth_indoor_select (seed 700; 8 generated scenes each, MMD^2 / KID / class-share TV):
# 3 + 3 0.901 / 298141 / 0.470, 10 + 10 0.904 / 199585 / 0.482, 50 + 50 0.979 / 664256 / 0.544, 100 + 100 0.843 /
# 2166899 / 0.577 (olsd_ros/configs/bench_generation_select.yaml). The noise-predicting stage 2 does not gain from
# more steps as kitti's x0 models do: 10 + 10 has the lowest KID at the MMD of 3 + 3.
generation_structure_steps: 10
generation_latent_steps: 10

# The measured default setting of these models (used where steps are 0: the node's and the CLI's default).
# Stage 2 is unconditional and predicts noise: 1 + 1 steps give 52.8 IoU, 3 + 3 58.2 (bench of 2026-12-15, 12
# held-out frames), below the scan alone (56.2) at 1 + 1 and above it at 3 + 3.
structure_steps: 3
latent_steps: 3

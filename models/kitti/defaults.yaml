# The measured default setting of these models (used where steps are 0: the node's and the CLI's default).
# Both conditional stages predict x0: the one-step estimates are the completion (bench steps sweep, 6 held-out
# frames: 1 + 1 58.0 / 13.9 in 0.89 s, 3 + 3 58.7 / 14.9 in 1.36 s; 1 + 1 is within the 1 s budget).
structure_steps: 1
latent_steps: 1

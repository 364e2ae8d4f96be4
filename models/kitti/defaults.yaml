# The measured default setting of these models (used where steps are 0: the node's and the CLI's default).
# Both conditional stages predict x0: the one-step estimates are the completion (bench steps sweep, 6 held-out
# frames: 1 + 1 58.0 / 13.9 in 0.89 s, 3 + 3 58.7 / 14.9 in 1.36 s; 1 + 1 is within the 1 s budget).
structure_steps: 1
latent_steps: 1
# Unconditional generation (`olsd generate`, the bench's generation rows) draws a scene from noise: the one-step x0
# estimate is the prior's mean, not a scene. DDIM steps per stage against the 8 ground-truth scenes of synth_kitti_select (seed
# 700; 8 generated scenes each, MMD^2 / KID / class-share TV): 1 + 1 0.932 / 223005 / 0.631, 10 + 10 0.775 / 207 /
# 0.202, 50 + 50 0.632 / 70 / 0.159, 100 + 100 0.580 / 59 / 0.161, 200 + 200 0.617 / 56 / 0.164
# (olsd_ros/configs/bench_generation_select.yaml).
generation_structure_steps: 100
generation_latent_steps: 100
# Before the refinement head, the voxels the decoded completion leaves empty and the scan did not carve take the
# class the front end's own completion gives them (segment/ is the LMSCNet-style baseline's network, read densely);
# the head was trained on such inputs (refine_kitti_fill.yaml, then refine_kitti_fill_keep.yaml) and decides which
# to keep.
front_end_fill: true
# The VAE's patch decoder runs its GEMMs in bfloat16 where the device does natively (a CPU with AVX512-BF16 or
# AMX, a CUDA GPU with bf16), float32 elsewhere: the same reconstruction (12 held-out frames: IoU 0.9202 -> 0.9205,
# mIoU over the classes present 0.7048 -> 0.7051) in about half the decoder's time; the head was trained on such
# completions (refine_kitti_next.yaml).
decoder_bf16: true

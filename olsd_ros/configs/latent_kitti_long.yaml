# Stage 2 for the continued VAE (vae_kitti_long.yaml), from the shipped latent model:
#   olsd train latent --config olsd_ros/configs/latent_kitti_long.yaml --init-from models/kitti/latent
# The first run encodes every ground-truth frame once with the VAE into data.cache (resumable); later runs reuse it.
stage: latent
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/latent_kitti_long
data:
  vae: runs/vae_kitti_long/model     # the trained VAE (its checksum is recorded; a cache of another VAE is refused)
  root: data/synth_kitti_train       # sequences/NN/voxels/*.label
  cache: runs/latent_cache_kitti_long_train
  val_root: data/synth_kitti_val
  val_cache: runs/latent_cache_kitti_long_val
  train_sequences: ["00", "01", "02", "03", "04", "05"]
  val_sequences: ["00", "01", "02"]
model:
  channels: [32, 64]                  # graph depths 5 and 4: 4x fewer FLOPs than latent_kitti
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  cross_depth: true
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: epsilon
  spacing: trailing
  clip: 4.0                        # x0 clip (scaled units) while sampling: latents are unit std
  eval: {timesteps: [50, 250, 500, 750], samples: 1, steps: 10}
train:
  steps: 1000
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 200
  ckpt_every: 100
  log_every: 25
  eval_batches: 4

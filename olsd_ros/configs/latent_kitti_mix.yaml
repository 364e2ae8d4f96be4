# Stage 2 (kitti's scan-conditioned latent model, trained on the first sensor's streets of synth_kitti_train)
# continued on the (scan, ground-truth latent) pairs of the real-like sensor's and the residential streets, as the
# 32-ring yards' stage 2 was (latent_yard_ring32.yaml: 31.6 -> 62.6 IoU before the head on its validation yards).
# Started at the end of the ninth stop; continue with --resume:
#   olsd train latent --config olsd_ros/configs/latent_kitti_mix.yaml --init-from models/kitti/latent
# Data: data/synth_kitti_mix of refine_kitti_decoder.yaml (train: residential 00-13, real-like 30-35; val 28-29,
# 44-45). The refinement head follows on its completions before it ships.
stage: latent
spec: kitti
seed: 31
device: auto
threads: 1
out: runs/latent_kitti_mix
data:
  vae: models/kitti/vae
  root: data/synth_kitti_mix
  cache: runs/latent_cache_kitti_mix
  segment: models/kitti/segment
  condition: runs/latent_cond_kitti_mix
  val_condition: runs/latent_cond_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
model:
  channels: [48, 96]
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  cross_depth: true
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: sample
  spacing: trailing
  clip: 4.0
  cond_dropout: 0.1
  eval: {timesteps: [50, 250, 500, 750, 999], samples: 1, steps: 3}
train:
  steps: 4000
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 50
  eval_batches: 6

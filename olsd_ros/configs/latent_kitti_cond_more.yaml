# The shipped scan-conditioned stage 2 (latent_kitti_cond.yaml) continued on five times the (scan, ground truth)
# pairs: its run overfit the 60 frames of sequences 00-05 (held-out MSE at high t rising from step 1000).
#   olsd train latent --config olsd_ros/configs/latent_kitti_cond_more.yaml --init-from models/kitti/latent
# Data: olsd synth --preset kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_train
#       (sequences 00-05 are the earlier training set; 300 ground-truth frames in all)
stage: latent
spec: kitti
seed: 1
device: auto
threads: 1
out: runs/latent_kitti_cond_more
data:
  vae: models/kitti/vae
  root: data/synth_kitti_train
  cache: runs/latent_cache_kitti_train30
  val_root: data/synth_kitti_val
  val_cache: runs/latent_cache_kitti_long_val
  segment: models/kitti/segment
  condition: runs/latent_cond_kitti_train30
  val_condition: runs/latent_cond_kitti_val
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29"]
  val_sequences: ["00", "01", "02"]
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
  ckpt_every: 250
  log_every: 50
  eval_batches: 6

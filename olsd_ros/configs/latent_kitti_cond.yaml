# Scan-conditioned stage 2: the graph U-Net takes each node's scan evidence (olsd_ros.latent.condition: the
# stage-1 scan features of its cell and the class shares of its hits, labeled by the segmentation front end),
# trained on (scan, ground-truth latents) pairs; condition dropout keeps unconditional generation.
#   olsd train latent --config olsd_ros/configs/latent_kitti_cond.yaml
# The first run also builds the scan-condition caches (one pass of the front end over the training scans).
# The shipped run was started for 6000 steps and stopped at 4500 for the session's time (exported with --resume
# and this config): its learning rate followed the 6000-step cosine schedule up to step 4500.
stage: latent
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/latent_kitti_cond
data:
  vae: models/kitti/vae              # the shipped VAE; its cache is reused (checksum-checked)
  root: data/synth_kitti_train
  cache: runs/latent_cache_kitti_long_train
  val_root: data/synth_kitti_val
  val_cache: runs/latent_cache_kitti_long_val
  segment: models/kitti/segment      # labels the scans' hits, as online
  condition: runs/latent_cond_kitti_train
  val_condition: runs/latent_cond_kitti_val
  train_sequences: ["00", "01", "02", "03", "04", "05"]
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
  prediction_type: sample            # x0: the one-step estimate is itself a completion
  spacing: trailing
  clip: 4.0
  cond_dropout: 0.1
  eval: {timesteps: [50, 250, 500, 750, 999], samples: 1, steps: 3}
train:
  steps: 4500
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 250
  log_every: 50
  eval_batches: 6

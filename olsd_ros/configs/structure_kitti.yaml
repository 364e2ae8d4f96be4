# Structure diffusion (stage 1), kitti preset: `olsd train structure --config olsd_ros/configs/structure_kitti.yaml`
stage: structure
spec: kitti
seed: 0
device: auto
out: runs/structure_kitti
data:
  root: data/synth_kitti          # sequences/NN/voxels/*.label (olsd synth output or SemanticKITTI)
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "09", "10"]
  val_sequences: ["08"]
  augment: true
model:
  channels: [32, 64, 128]
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: epsilon
  spacing: trailing
  clip: 1.0
  eval: {timesteps: [50, 250, 500, 750], samples: 4, steps: 10}
train:
  steps: 20000
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 500
  grad_clip: 1.0
  ema_decay: 0.999
  num_workers: 2
  eval_every: 1000
  ckpt_every: 1000
  log_every: 50
  eval_batches: 8

# Scan-conditioned stage 1 for indoor scenes (the kitti recipe: x0 prediction, condition dropout), trained on
# (scan, ground truth) pairs of the indoor training sequences, on the projective carving's features:
#   olsd train structure --config olsd_ros/configs/structure_indoor_cond.yaml
# Data: olsd synth --preset indoor --seed 100 --sequences 12 --frames 20 --gt-every 2 --out data/synth_indoor_train
stage: structure
spec: indoor
seed: 0
device: auto
threads: 1
out: runs/structure_indoor_cond
data:
  root: data/synth_indoor_train    # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10"]
  val_sequences: ["11"]
  augment: true
model:
  channels: [16, 32, 64]
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  spacing: trailing
  clip: 1.0
  condition: [hit, free, unknown, points, fill, fill_low, column_min, column_max, height]
  cond_dropout: 0.15
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 2500
  batch_size: 4
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

# Fine-tune of structure_kitti_cond.yaml's model on the scan features as the pipeline now computes them (the coarse
# tri-state from the projective fine carving, ~10x faster than the coarse ray carving the first run saw):
#   olsd train structure --config olsd_ros/configs/structure_kitti_cond_proj.yaml --init-from runs/structure_kitti_cond/model
# Data: as structure_kitti_cond.yaml. Dropout 0.1: the first run overfit its 50 frames (held-out coarse IoU 0.47
# at step 1250, 0.44 at 3500).
stage: structure
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/structure_kitti_cond_proj
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04"]
  val_sequences: ["05"]
  augment: true
model:
  channels: [16, 32, 64]
  blocks_per_level: 1
  groups: 8
  dropout: 0.1
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  spacing: trailing
  clip: 1.0
  condition: [hit, free, unknown, points, fill, fill_low, column_min, column_max, height]
  cond_dropout: 0.15
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 1000
  batch_size: 4
  lr: 0.00025
  weight_decay: 0.01
  warmup_steps: 20
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

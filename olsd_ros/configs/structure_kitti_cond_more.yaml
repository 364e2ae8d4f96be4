# The shipped stage 1 (structure_kitti_cond_proj.yaml) continued on six times the (scan, ground truth) pairs: the
# earlier runs overfit their 50 frames (held-out coarse IoU 0.47 at step 1250, 0.44 at 3500).
#   olsd train structure --config olsd_ros/configs/structure_kitti_cond_more.yaml --init-from models/kitti/structure
# Data: olsd synth --preset kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_train
#       (train: 00-04 and 06-29, 290 ground-truth frames; val: 05, as before)
stage: structure
spec: kitti
seed: 1
device: auto
threads: 1
out: runs/structure_kitti_cond_more
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29"]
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
  steps: 1500
  batch_size: 4
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

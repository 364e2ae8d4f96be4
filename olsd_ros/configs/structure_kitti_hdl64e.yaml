# The shipped stage 1 (structure_kitti_cond_more.yaml) continued on scans of the real-like sensor (issue 13):
#   olsd train structure --config olsd_ros/configs/structure_kitti_hdl64e.yaml --init-from models/kitti/structure
# Data: olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_hdl64e_train
#       (train: 00-13; val: 28-29)
# Not shipped: held-out coarse IoU of 1-step completions on 28-29 fell to 0.682 against the shipped stage's 0.713
# (140 pairs overfit; models/kitti/README.md). Kept as the record of the run.
stage: structure
spec: kitti
seed: 3
device: auto
threads: 1
out: runs/structure_kitti_hdl64e
data:
  root: data/synth_kitti_hdl64e_train    # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["28", "29"]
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
  steps: 700
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

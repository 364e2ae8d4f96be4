# The shipped stage 1 (structure_kitti_cond_more.yaml, third run) continued with the condition dropped for half the
# samples: generation's structures are its unconditional samples, and the 0.15 share it had trained that mode on is
# what fails (stage 2 and the decoder on the true structures of real scenes score MMD^2 0.407 / KID 13.8 against
# the held-out scenes, below the real-vs-real floor 0.566 / 46.5; on stage 1's own structures 0.788 / 470).
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen.yaml --init-from models/kitti/structure
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen.yaml --resume      # to continue
# Data: data/synth_kitti_train of structure_kitti_cond_more.yaml (train: 00-04 and 06-29; val: 05).
stage: structure
spec: kitti
seed: 11
device: auto
threads: 1
out: runs/structure_kitti_gen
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
  cond_dropout: 0.5
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 2400
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 400
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

# Stage 1 for the 32-ring sensor on yards (issue 13, item 6): the shipped kitti stage 1 continued on yard scenes of
# `ring32_measured` (sensor 0.5-1.3 m up; docs/sim_vs_real.md), in parts of 1500 steps that fit a session (the
# first 3000-step run was lost with its machine before it was committed):
#   olsd train structure --config olsd_ros/configs/structure_yard_ring32.yaml --init-from models/kitti/structure
#   olsd train structure --config olsd_ros/configs/structure_yard_ring32.yaml --init-from models/ring32/structure
#     (each later part, from the committed weights of the one before)
# Data: olsd synth --preset kitti --sensor ring32_measured --yard 1.0 --seed 500 --sequences 30 --frames 20 \
#         --gt-every 2 --out data/synth_kitti_yard_train          (train 00-27, val 28-29)
#       olsd synth --preset kitti --sensor ring32_measured --yard 1.0 --seed 900 --sequences 3 --frames 20 \
#         --gt-every 5 --out data/synth_kitti_yard_val            (held out)
stage: structure
spec: kitti
seed: 9
device: auto
threads: 1
out: runs/structure_yard_ring32
data:
  root: data/synth_kitti_yard_train
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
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
  steps: 1500
  batch_size: 4
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 300
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

# Stage 1 for the 32-ring sensor on yards (structure_yard_ring32.yaml, shipped in models/ring32/structure) continued
# on scan features carved with the grazing margin, the carving of models/ring32's pipeline (defaults.yaml):
#   olsd train structure --config olsd_ros/configs/structure_yard_ring32_grazing.yaml \
#     --init-from models/ring32/structure
# Data: data/synth_kitti_yard_train of structure_yard_ring32.yaml.
stage: structure
spec: kitti
seed: 24
device: auto
threads: 1
out: runs/structure_yard_ring32_grazing
data:
  root: data/synth_kitti_yard_train
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
  augment: true
  carving_margin: grazing         # the features' carving (grid/carving.py MARGINS), as models/ring32 carves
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

# Structure diffusion (stage 1), indoor preset, sized for a 2-core CPU:
#   olsd train structure --config olsd_ros/configs/structure_indoor.yaml
# Data: olsd synth --preset indoor --seed 100 --sequences 12 --frames 20 --gt-every 2 --out data/synth_indoor_train
stage: structure
spec: indoor
seed: 0
device: auto
threads: 1
out: runs/structure_indoor
data:
  root: data/synth_indoor_train    # sequences/NN/voxels/*.label (olsd synth output or SemanticKITTI)
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10"]
  val_sequences: ["11"]
  augment: true
model:
  channels: [16, 32, 64]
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
  steps: 1000
  batch_size: 4
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 1
  eval_every: 400
  ckpt_every: 250
  log_every: 25
  eval_batches: 4

stage: structure
spec: kitti
model:
  channels:
  - 16
  - 32
  - 64
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  coarse:
  - 32
  - 32
  - 16
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: epsilon
  spacing: trailing
  clip: 1.0
provenance:
  steps: 1200
  seed: 0
  wall_time_s: 1029.8
  world_size: 1
  device: cpu
  data:
    root: data/synth_kitti_train
    train_sequences:
    - '00'
    - '01'
    - '02'
    - '03'
    - '04'
    val_sequences:
    - '05'
    augment: true
  train:
    steps: 1200
    batch_size: 4
    lr: 0.0005
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 100
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 1
    eval_every: 400
    ckpt_every: 250
    log_every: 25
    eval_batches: 4
  git_revision: abd46ed69faaaafb3e5378295cfbcbcd38d08aa4
  torch: 2.13.0+cpu
  date: '2026-12-14T01:47:51Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: ac2d3b7d380a7c198887344703114580cc1da6d424a06426a6e51a9471f18fcc

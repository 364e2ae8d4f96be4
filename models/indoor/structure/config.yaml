stage: structure
spec: indoor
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
  steps: 1000
  seed: 0
  wall_time_s: 2110.6
  world_size: 1
  device: cpu
  data:
    root: data/synth_indoor_train
    train_sequences:
    - '00'
    - '01'
    - '02'
    - '03'
    - '04'
    - '05'
    - '06'
    - '07'
    - 08
    - 09
    - '10'
    val_sequences:
    - '11'
    augment: true
  train:
    steps: 1000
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
  git_revision: b3ac1053ba11ab7104eafcdbd47408a44c87713c-dirty
  torch: 2.13.0+cpu
  date: '2026-12-14T03:47:39Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: 32fd7378ac4cd194010a476a32a28289ff73a1c453760fbbcc44a003e351dcd7

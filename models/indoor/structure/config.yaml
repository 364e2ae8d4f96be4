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
  beta_schedule: cosine
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: sample
  spacing: trailing
  clip: 1.0
  condition:
  - hit
  - free
  - unknown
  - points
  - fill
  - fill_low
  - column_min
  - column_max
  - height
  cond_dropout: 0.15
provenance:
  steps: 2500
  seed: 0
  wall_time_s: 2252.9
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
    steps: 2500
    batch_size: 4
    lr: 0.0005
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 100
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 0
    eval_every: 250
    ckpt_every: 100
    log_every: 25
    eval_batches: 3
  git_revision: unknown
  torch: 2.13.0+cpu
  date: '2026-12-15T07:33:44Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: d36521fb565b870aa20bdd59850012eb040363a3561156a476706481371edff4

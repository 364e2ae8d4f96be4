stage: lmscnet
spec: indoor
model:
  grid:
  - 128
  - 128
  - 32
  num_classes: 13
  channels:
  - 32
  - 48
  - 64
  - 80
  groups: 8
  head_channels: 4
  head_dilations:
  - 1
  - 2
  class_weights:
  - 0.05842
  - 0.08441
  - 0.07331
  - 1.0
  - 0.08952
  - 0.09326
  - 0.10396
  - 0.10303
  - 0.08476
  - 0.08693
  - 0.0934
  - 0.08481
  - 0.09074
provenance:
  steps: 600
  seed: 0
  wall_time_s: 1659.7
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
    steps: 600
    batch_size: 2
    lr: 0.002
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 1
    eval_every: 200
    ckpt_every: 100
    log_every: 20
    eval_batches: 5
  git_revision: b662350a7f76515fae0e6d1fb4d4b22cd83c2270-dirty
  torch: 2.13.0+cpu
  date: '2026-12-14T03:44:36Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: 9fe2b90e95f44f3d3f695fd90ded2de72b78196508546a6ceb11e550a55043d3

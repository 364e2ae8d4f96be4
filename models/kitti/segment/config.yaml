stage: segment
spec: kitti
model:
  grid:
  - 256
  - 256
  - 32
  num_classes: 20
  channels:
  - 16
  - 32
  - 48
  - 64
  groups: 8
  head_channels: 4
  head_dilations:
  - 1
  class_weights:
  - 1.0
  - 0.09295
  - 0.1382
  - 1.0
  - 1.0
  - 1.0
  - 0.13694
  - 0.17761
  - 1.0
  - 0.08449
  - 0.09732
  - 0.08886
  - 0.20274
  - 0.08721
  - 0.09827
  - 0.08925
  - 0.10511
  - 0.09373
  - 0.12118
  - 0.21086
provenance:
  steps: 1500
  seed: 0
  wall_time_s: 1974.3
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
    crop:
    - 128
    - 128
  train:
    steps: 1500
    batch_size: 2
    lr: 0.002
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 0
    eval_every: 250
    ckpt_every: 100
    log_every: 20
    eval_batches: 3
  git_revision: 980b3674d29cff62666b571edb94f72c790097a6-dirty
  torch: 2.13.0+cpu
  date: '2026-12-15T04:52:33Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: 2be0d0e4818f6042f5b31792e1541e4ea371c3d0c800ec805b62c06ec8917a35

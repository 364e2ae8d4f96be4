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
  - 0.086
  - 0.12265
  - 1.0
  - 0.12266
  - 1.0
  - 0.11926
  - 0.14868
  - 1.0
  - 0.078
  - 0.09005
  - 0.08093
  - 0.20364
  - 0.07951
  - 0.09138
  - 0.08029
  - 0.09336
  - 0.08158
  - 0.10631
  - 0.14142
provenance:
  steps: 900
  seed: 3
  wall_time_s: 893.6
  world_size: 1
  device: cpu
  data:
    root: data/synth_kitti_hdl64e_train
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
    - '11'
    - '12'
    - '13'
    val_sequences:
    - '28'
    - '29'
    augment: true
    crop:
    - 128
    - 128
  train:
    steps: 900
    batch_size: 2
    lr: 0.0005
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
  git_revision: unknown
  torch: 2.13.0+cpu
  date: '2026-12-18T01:13:27Z'
  init_from:
    dir: models/kitti/segment
    sha256: 2be0d0e4818f6042f5b31792e1541e4ea371c3d0c800ec805b62c06ec8917a35
    steps: 1500
    wall_time_s: 1974.3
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
    init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 1c13b34ae601c30905d78491be9f378c9b2d176c38641f0fe6d535a5408a6648

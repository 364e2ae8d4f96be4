stage: lmscnet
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
  - 0.05882
  - 0.08282
  - 0.11918
  - 1.0
  - 1.0
  - 1.0
  - 0.12354
  - 0.13487
  - 1.0
  - 0.07534
  - 0.08581
  - 0.07859
  - 0.14308
  - 0.0824
  - 0.08801
  - 0.07699
  - 0.09467
  - 0.07775
  - 0.10451
  - 0.16119
provenance:
  steps: 1500
  seed: 0
  wall_time_s: 1903.7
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
    lr: 0.001
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 1
    eval_every: 400
    ckpt_every: 100
    log_every: 20
    eval_batches: 5
  git_revision: 9a4248f4e829f201ffa9927d707e5bad495476e8
  torch: 2.13.0+cpu
  date: '2026-12-15T06:53:43Z'
  init_from:
    dir: models/kitti/lmscnet
    sha256: d74d31765e557fc3075e131edc5f220a2c0e43bfcf0a14dc7121601f4bf8e3ba
    steps: 1500
    wall_time_s: 1807.4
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
    init_from:
      dir: models/kitti/lmscnet
      sha256: d6e3f4a1ec9480c7e1f52a8b8bad0c7e958afe9eae969702bfbecbbc0bef0db3
      steps: 1600
      wall_time_s: 1149.0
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
  sha256: f77a1f20375b35d74792d5551c612d424f9d843f2c8eff6650d640da1e347e29

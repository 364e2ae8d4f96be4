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
  - 0.05675
  - 0.07884
  - 0.07251
  - 1.0
  - 0.08785
  - 0.09583
  - 0.08773
  - 0.09319
  - 0.08381
  - 0.08605
  - 0.0877
  - 0.08685
  - 0.08994
provenance:
  steps: 600
  seed: 2
  wall_time_s: 874.0
  world_size: 1
  device: cpu
  data:
    root: data/synth_indoor_more
    train_sequences:
    - '12'
    - '13'
    - '14'
    - '15'
    - '16'
    - '17'
    - '18'
    - '19'
    - '20'
    - '21'
    - '22'
    - '23'
    - '24'
    - '25'
    - '26'
    - '27'
    val_sequences:
    - '28'
    - '29'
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
  git_revision: unknown
  torch: 2.13.0+cpu
  date: '2026-12-17T23:41:26Z'
  init_from:
    dir: runs/lmscnet_indoor_keep/model
    sha256: c6c50716ee8453b27c51c62f7fed7ea62b704d8bfe7d054d404b06f8326a9356
    steps: 600
    wall_time_s: 934.0
    data:
      root: data/synth_indoor_more
      train_sequences:
      - '12'
      - '13'
      - '14'
      - '15'
      - '16'
      - '17'
      - '18'
      - '19'
      - '20'
      - '21'
      - '22'
      - '23'
      - '24'
      - '25'
      - '26'
      - '27'
      val_sequences:
      - '28'
      - '29'
      augment: true
    init_from:
      dir: models/indoor/lmscnet
      sha256: ebc78251e397c9cebcb49f5234d5456c42abcfeedf4912148fe09143b6e6a782
      steps: 600
      wall_time_s: 1580.0
      data:
        root: data/synth_indoor_more
        train_sequences:
        - '12'
        - '13'
        - '14'
        - '15'
        - '16'
        - '17'
        - '18'
        - '19'
        - '20'
        - '21'
        - '22'
        - '23'
        - '24'
        - '25'
        - '26'
        - '27'
        val_sequences:
        - '28'
        - '29'
        augment: true
      init_from:
        dir: models/indoor/lmscnet
        sha256: 9fe2b90e95f44f3d3f695fd90ded2de72b78196508546a6ceb11e550a55043d3
        steps: 600
        wall_time_s: 1659.7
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
        init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 6b9b892296295be4de71121021d5c545d309a6bf65f24b1247c6d2b141742995

stage: structure
spec: kitti
model:
  channels:
  - 16
  - 32
  - 64
  blocks_per_level: 1
  groups: 8
  dropout: 0.1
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
  steps: 1500
  seed: 24
  wall_time_s: 1890.2
  world_size: 1
  device: cpu
  data:
    root: data/synth_kitti_yard_train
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
    carving_margin: grazing
  train:
    steps: 1500
    batch_size: 4
    lr: 0.0003
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 0
    eval_every: 300
    ckpt_every: 100
    log_every: 25
    eval_batches: 3
  git_revision: 27c9ad5d93419aad234ae7b6dd857831d202381b
  torch: 2.13.0+cpu
  date: '2026-12-18T21:19:10Z'
  init_from:
    dir: models/ring32/structure
    sha256: 96b18068d640e3645a7beb7d86262b166fad8e37026f8391bc5a081db1a28d8d
    steps: 1500
    wall_time_s: 2138.3
    data:
      root: data/synth_kitti_yard_train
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
      dir: models/kitti/structure
      sha256: 3008101d889113474cb14d13270330be68aadf7f6b1021bf28b40970c460315f
      steps: 1500
      wall_time_s: 2497.9
      data:
        root: data/synth_kitti_train
        train_sequences:
        - '00'
        - '01'
        - '02'
        - '03'
        - '04'
        - '06'
        - '07'
        - 08
        - 09
        - '10'
        - '11'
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
        - '28'
        - '29'
        val_sequences:
        - '05'
        augment: true
      init_from:
        dir: models/kitti/structure
        sha256: d041f6fcea0d839b0380d495755026b576a7f7ff19f73419581b5739f608f457
        steps: 1000
        wall_time_s: 1139.7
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
        init_from:
          dir: runs/structure_kitti_cond/model
          sha256: d5848a1661bfeed8b7ae960a702f35e14592831cd5d4c022f330ad0510c3d937
          steps: 3500
          wall_time_s: 2938.1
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
          init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: bb5877b53519bf256dfae9ed8c97861b7501bdbc9620954f9b18d0557f852d36

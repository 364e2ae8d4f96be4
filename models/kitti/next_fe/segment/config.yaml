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
  - 0.08315
  - 0.13127
  - 1.0
  - 0.11078
  - 1.0
  - 0.11215
  - 0.13428
  - 1.0
  - 0.07682
  - 0.0848
  - 0.07764
  - 0.13195
  - 0.07698
  - 0.09153
  - 0.0762
  - 0.08947
  - 0.08306
  - 0.10491
  - 0.14554
provenance:
  steps: 2000
  seed: 32
  wall_time_s: 3093.6
  world_size: 1
  device: cpu
  data:
    root: data/synth_kitti_mix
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
    - '30'
    - '31'
    - '32'
    - '33'
    - '34'
    - '35'
    val_sequences:
    - '28'
    - '29'
    - '44'
    - '45'
    augment: true
    crop:
    - 128
    - 128
  train:
    steps: 2000
    batch_size: 2
    lr: 0.0003
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 0
    eval_every: 500
    ckpt_every: 100
    log_every: 20
    eval_batches: 10
    max_wall_s: null
  git_revision: 527d0984a6a2ee85e72c645258139c13a86d050e-dirty
  torch: 2.13.0+cpu
  date: '2026-12-20T08:01:40Z'
  init_from:
    dir: models/kitti/segment
    sha256: 1c13b34ae601c30905d78491be9f378c9b2d176c38641f0fe6d535a5408a6648
    steps: 900
    wall_time_s: 893.6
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
  sha256: 26b16f50758dccac20dd35216177c667620b36eaa87ced210f7e541aa9e5a62f

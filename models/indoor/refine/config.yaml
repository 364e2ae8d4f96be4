stage: refine
spec: indoor
model:
  grid:
  - 128
  - 128
  - 32
  num_classes: 13
  embed: 4
  squeeze: 32
  channels:
  - 16
  - 32
  - 48
  groups: 8
  head_channels: 4
  reach: 2
  prior: 4.0
  threshold: 0.55  # chosen after training on the validation cache (28-29) by IoU + mIoU; trained at 0.5 (model card)
  upstream:
    vae: 4ab4331d72c4a5fc1e751c3b7d1da1515b504953aa1f6cf633a9e393c55107b0
    structure: d36521fb565b870aa20bdd59850012eb040363a3561156a476706481371edff4
    latent: e6460c4c76cd408ea5be0c20f0cc8eeb5f58e50b1cd60e25b02d7046429c5723
  class_weights:
  - 0.06624
  - 0.08035
  - 0.07252
  - 1.0
  - 0.08786
  - 0.09587
  - 0.0914
  - 0.09411
  - 0.08426
  - 0.08672
  - 0.08811
  - 0.08854
  - 0.09069
provenance:
  steps: 3000
  seed: 0
  wall_time_s: 1586.0
  world_size: 1
  device: cpu
  data:
    model: models/indoor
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
    cache: runs/refine_cache_indoor_more
    val_cache: runs/refine_cache_indoor_more
    augment: true
    keep_weight: 0.05
  train:
    steps: 3000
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
    eval_batches: 5
  git_revision: unknown
  torch: 2.13.0+cpu
  date: '2026-12-17T23:07:30Z'
  init_from:
    dir: models/indoor/refine
    sha256: 7f63f33c43e3f756129c8d00f5d96b5da72823c0279f8875693b7c45f172221a
    steps: 3000
    wall_time_s: 1728.0
    data:
      model: models/indoor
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
      cache: runs/refine_cache_indoor_more
      val_cache: runs/refine_cache_indoor_more
      augment: true
    init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 701efb3ec5fb3aa46020e7e96597e69cb3021c590ec75afb513e8ede6a0604ab

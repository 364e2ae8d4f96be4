stage: latent
spec: kitti
model:
  latent_dim: 16
  channels:
  - 48
  - 96
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  full_depth: 3
  cross_depth: true
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: sample
  spacing: trailing
  clip: 4.0
  cond_channels: 28
  cond_dropout: 0.1
  scale:
    mean:
    - 0.037542776378972326
    - -0.013371429912660045
    - -0.29690210099853154
    - -0.21480449691223039
    - -0.11431457175853639
    - -0.10280927349032429
    - -0.055592751014322296
    - 0.1242592905036425
    - -0.028356540846922892
    - -0.5063955525095718
    - -0.33710417000866366
    - -0.06059269836304588
    - -0.27081667212836935
    - 0.17657839645461573
    - -0.059135345757933916
    - -0.23122567609209546
    std: 1.409072345835923
  vae_sha256: 210a949a9323e0a6b76ceca40df17e896b4381ba54e0000e734d6458df460334
  eval:
    timesteps:
    - 50
    - 250
    - 500
    - 750
    - 999
    samples: 1
    steps: 3
provenance:
  steps: 4000
  seed: 1
  wall_time_s: 4530.8
  world_size: 1
  device: cpu
  data:
    vae: models/kitti/vae
    root: data/synth_kitti_train
    cache: runs/latent_cache_kitti_train30
    val_root: data/synth_kitti_val
    val_cache: runs/latent_cache_kitti_long_val
    segment: models/kitti/segment
    condition: runs/latent_cond_kitti_train30
    val_condition: runs/latent_cond_kitti_val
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
    - '28'
    - '29'
    val_sequences:
    - '00'
    - '01'
    - '02'
  train:
    steps: 4000
    batch_size: 2
    lr: 0.0003
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 100
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 0
    eval_every: 500
    ckpt_every: 250
    log_every: 50
    eval_batches: 6
  git_revision: unknown
  torch: 2.13.0+cpu
  date: '2026-12-17T17:54:21Z'
  init_from:
    dir: models/kitti/latent
    sha256: ed08d476f8cfeef12b28050a2ece7db128e66d142035563ede1aa33fe042bbc2
    steps: 4500
    wall_time_s: 4880.3
    data:
      vae: models/kitti/vae
      root: data/synth_kitti_train
      cache: runs/latent_cache_kitti_long_train
      val_root: data/synth_kitti_val
      val_cache: runs/latent_cache_kitti_long_val
      segment: models/kitti/segment
      condition: runs/latent_cond_kitti_train
      val_condition: runs/latent_cond_kitti_val
      train_sequences:
      - '00'
      - '01'
      - '02'
      - '03'
      - '04'
      - '05'
      val_sequences:
      - '00'
      - '01'
      - '02'
    init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: a91d98d76bea6ce75338eb61a501e6bd8d54ba2ce4c0b489625e8803c9d294ad

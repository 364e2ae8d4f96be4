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
    - -0.010027417296744731
    - 0.02727401917592907
    - -0.29537740580551836
    - -0.2080499507914247
    - -0.14402898142696008
    - -0.051645848287868903
    - -0.09276558940380045
    - 0.09879478510089179
    - -0.09713005006773388
    - -0.5339844115517894
    - -0.3207869419058611
    - -0.09515114705362737
    - -0.21689134015700687
    - 0.19556785552273523
    - -0.09262990410223956
    - -0.2730393486224455
    std: 1.4173681803777258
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
  steps: 4500
  seed: 0
  wall_time_s: 4880.3
  world_size: 1
  device: cpu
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
  train:
    steps: 4500
    batch_size: 2
    lr: 0.0005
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
  date: '2026-12-15T07:44:21Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: ed08d476f8cfeef12b28050a2ece7db128e66d142035563ede1aa33fe042bbc2

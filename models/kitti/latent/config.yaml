stage: latent
spec: kitti
model:
  latent_dim: 16
  channels:
  - 32
  - 64
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  full_depth: 3
  cross_depth: true
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: epsilon
  spacing: trailing
  clip: 4.0
  scale:
    mean:
    - -0.25824566476700794
    - -0.018254556339695426
    - -0.6165320846256118
    - -0.2809035466551706
    - -0.08623822800007303
    - 0.11001552399031286
    - 0.1277439756842148
    - 0.183540167870934
    - 0.04435438903357253
    - -0.5708321513955454
    - -0.5251193895317318
    - 0.14770461479023583
    - -0.3429706491742375
    - 0.105474181956437
    - 0.011299755077010596
    - -0.4270248628250844
    std: 1.7230723075480676
  vae_sha256: 4f24b9fb4d4aa4f1dc2380aad4ff78445deaf1be4349ed9aa7de27eb876be84e
  eval:
    timesteps:
    - 50
    - 250
    - 500
    - 750
    samples: 1
    steps: 10
provenance:
  steps: 1500
  seed: 0
  wall_time_s: 2372.9
  world_size: 1
  device: cpu
  data:
    vae: runs/vae_kitti/model
    root: data/synth_kitti_train
    cache: runs/latent_cache_kitti_train
    val_root: data/synth_kitti_val
    val_cache: runs/latent_cache_kitti_val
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
    steps: 1500
    batch_size: 2
    lr: 0.0005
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
    log_every: 25
    eval_batches: 4
  git_revision: e073962106944df3908c19f62014af40a2c04570
  torch: 2.13.0+cpu
  date: '2026-12-14T04:08:52Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: aa5555a48cf0b5a34dce9d1ef4fbef26513bc0fe3680664fa25d1dc89f375a51

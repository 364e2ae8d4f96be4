stage: latent
spec: indoor
model:
  latent_dim: 16
  channels:
  - 64
  - 128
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
    - 0.6362415092932321
    - -0.02421422437553835
    - -0.479645569645566
    - 0.1703040131067634
    - -0.0004116662819970776
    - 0.1511422162670428
    - 0.2877898386053372
    - -0.3188899719168869
    - 0.37605778915800325
    - -0.22059449745954082
    - -0.6318656087905361
    - -0.032747475879600425
    - 0.03545043702149502
    - 0.3795674666477241
    - 0.1959814978143379
    - -0.45750991782173905
    std: 1.796061581142972
  vae_sha256: 4ab4331d72c4a5fc1e751c3b7d1da1515b504953aa1f6cf633a9e393c55107b0
  eval:
    timesteps:
    - 50
    - 250
    - 500
    - 750
    samples: 1
    steps: 10
provenance:
  steps: 1200
  seed: 0
  wall_time_s: 830.9
  world_size: 1
  device: cpu
  data:
    vae: runs/vae_indoor/model
    root: data/synth_indoor_train
    cache: runs/latent_cache_indoor_train
    val_root: data/synth_indoor_val
    val_cache: runs/latent_cache_indoor_val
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
    val_sequences:
    - '00'
    - '01'
    - '02'
  train:
    steps: 1200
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
  git_revision: 7693a3ea792d3eb940d15b4d4e17701ecccfa537
  torch: 2.13.0+cpu
  date: '2026-12-14T04:17:53Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: e6460c4c76cd408ea5be0c20f0cc8eeb5f58e50b1cd60e25b02d7046429c5723

stage: vae
spec: indoor
model:
  num_classes: 13
  patch:
  - 2
  - 2
  - 1
  full_depth: 3
  depth_stop: 5
  channels:
  - 32
  - 64
  latent_dim: 16
  resblocks: 1
  groups: 8
  patch_embed: 16
  patch_hidden: 16
  cross_depth: true
  loss:
    beta: 0.001
    split_weight: 1.0
    class_weight_power: 0.5
    weight_frames: 16
    class_weights:
    - 0.58348
    - 1.0532
    - 0.65906
    - 36.87971
    - 2.64362
    - 2.78298
    - 4.01138
    - 4.60984
    - 1.70683
    - 2.71957
    - 3.03004
    - 2.59178
    - 3.12378
provenance:
  steps: 800
  seed: 0
  wall_time_s: 2076.8
  world_size: 1
  device: cpu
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
    - '11'
    val_root: data/synth_indoor_val
    val_sequences:
    - '00'
    - '01'
    - '02'
    crop:
    - 64
    - 64
  train:
    steps: 800
    batch_size: 2
    lr: 0.002
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 100
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 1
    eval_every: 200
    ckpt_every: 100
    log_every: 10
    eval_batches: 6
  git_revision: c90e4a39d687b443f646090b050098d1f724606b
  torch: 2.13.0+cpu
  date: '2026-12-14T03:47:47Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: 4ab4331d72c4a5fc1e751c3b7d1da1515b504953aa1f6cf633a9e393c55107b0

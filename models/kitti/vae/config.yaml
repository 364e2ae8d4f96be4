stage: vae
spec: kitti
model:
  num_classes: 20
  patch:
  - 4
  - 4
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
    class_weight_power: 0.2
    weight_frames: 16
    class_weights:
    - 0.80529
    - 1.34065
    - 2.87343
    - 4.44513
    - 4.44513
    - 4.44513
    - 2.965
    - 4.44513
    - 4.44513
    - 1.11512
    - 1.47956
    - 1.26215
    - 4.44513
    - 1.418
    - 1.98532
    - 1.0108
    - 1.90083
    - 1.25862
    - 2.00791
    - 3.63678
provenance:
  steps: 2000
  seed: 1
  wall_time_s: 4183.9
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
    - '05'
    val_root: data/synth_kitti_val
    val_sequences:
    - '00'
    - '01'
    - '02'
    crop:
    - 128
    - 128
  train:
    steps: 2000
    batch_size: 2
    lr: 0.001
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 0
    eval_every: 250
    ckpt_every: 100
    log_every: 10
    eval_batches: 3
  git_revision: 980b3674d29cff62666b571edb94f72c790097a6-dirty
  torch: 2.13.0+cpu
  date: '2026-12-15T04:36:16Z'
  init_from:
    dir: models/kitti/vae
    sha256: 4f24b9fb4d4aa4f1dc2380aad4ff78445deaf1be4349ed9aa7de27eb876be84e
    steps: 800
    wall_time_s: 1304.0
    data:
      root: data/synth_kitti_train
      train_sequences:
      - '00'
      - '01'
      - '02'
      - '03'
      - '04'
      - '05'
      val_root: data/synth_kitti_val
      val_sequences:
      - '00'
      - '01'
      - '02'
      crop:
      - 128
      - 128
    init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 210a949a9323e0a6b76ceca40df17e896b4381ba54e0000e734d6458df460334

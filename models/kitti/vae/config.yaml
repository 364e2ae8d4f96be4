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
    class_weight_power: 0.5
    weight_frames: 16
    class_weights:
    - 0.51326
    - 1.83547
    - 12.34425
    - 36.74281
    - 36.74281
    - 36.74281
    - 13.35128
    - 36.74281
    - 36.74281
    - 1.15816
    - 2.34853
    - 1.57849
    - 36.74281
    - 2.11182
    - 4.89821
    - 0.90599
    - 4.39358
    - 1.56746
    - 5.03877
    - 22.24619
provenance:
  steps: 800
  seed: 0
  wall_time_s: 1304.0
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
  git_revision: abd46ed69faaaafb3e5378295cfbcbcd38d08aa4
  torch: 2.13.0+cpu
  date: '2026-12-14T01:52:04Z'
format_version: 1
weights:
  file: model.safetensors
  sha256: 4f24b9fb4d4aa4f1dc2380aad4ff78445deaf1be4349ed9aa7de27eb876be84e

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
  encoder_from:
    dir: models/kitti/vae
    vae_sha256: 210a949a9323e0a6b76ceca40df17e896b4381ba54e0000e734d6458df460334
    encoder_sha256: 28140bea388785c293d85af535efeb7eb2000b9bc1ddb3fdbead3753143ecf30
provenance:
  steps: 4000
  seed: 24
  wall_time_s: 6343.7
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
    val_root: data/synth_kitti_val
    val_sequences:
    - '00'
    - '01'
    - '02'
    crop:
    - 128
    - 128
  train:
    steps: 4000
    batch_size: 2
    lr: 0.0005
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.995
    num_workers: 0
    eval_every: 500
    ckpt_every: 100
    log_every: 10
    eval_batches: 3
  git_revision: b91c9cd2919cfd7eaa3ee0de942cd9f8d2fe9e4e
  torch: 2.13.0+cpu
  date: '2026-12-19T21:01:29Z'
  init_from:
    dir: models/kitti/vae
    sha256: 210a949a9323e0a6b76ceca40df17e896b4381ba54e0000e734d6458df460334
    steps: 2000
    wall_time_s: 4183.9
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
  sha256: 72da38276dceb25045dacfc1a5145c523f18a415b24489992248f0e93858ab05

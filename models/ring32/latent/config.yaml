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
    - 0.1510708054701918
    - -0.1464791655691268
    - -0.13456525045329615
    - -0.4692610282852336
    - -0.07754365789068
    - -0.0880864359447802
    - -0.23109045313205898
    - 0.005724108629785756
    - -0.09233726328697844
    - -0.366184878542613
    - -0.19377898791842238
    - -0.1677312597281928
    - 0.059420475037547146
    - 0.12891806184581306
    - -0.22568283401469436
    - -0.24178289142458728
    std: 1.3939829796320282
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
  seed: 27
  wall_time_s: 2213.3
  world_size: 1
  device: cpu
  data:
    vae: models/kitti/vae
    root: data/synth_kitti_yard_train
    cache: runs/latent_cache_yard_train
    segment: models/kitti/segment
    condition: runs/latent_cond_yard_grazing
    val_condition: runs/latent_cond_yard_grazing
    carving_margin: grazing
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
    val_sequences:
    - '28'
    - '29'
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
    ckpt_every: 100
    log_every: 50
    eval_batches: 6
  git_revision: 08de189abf3d1e87339573162d9eb2c828af94ca
  torch: 2.13.0+cpu
  date: '2026-12-19T22:16:51Z'
  init_from:
    dir: models/kitti/latent
    sha256: a91d98d76bea6ce75338eb61a501e6bd8d54ba2ce4c0b489625e8803c9d294ad
    steps: 4000
    wall_time_s: 4530.8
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
  sha256: e3c474abedc6ec6b62045a36c8e2f1b9724008057febd7ce72c977c1d4ffde5d

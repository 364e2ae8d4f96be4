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
    - -0.030083643188038238
    - 0.08265981586710394
    - -0.30087369411035036
    - -0.14825370356640807
    - -0.15834768614934733
    - 0.010477345658816563
    - -0.12270057954566374
    - 0.08228908468293947
    - -0.13727099166061904
    - -0.5646377330892752
    - -0.34489920927054496
    - -0.09839206015895993
    - -0.19157903476884128
    - 0.23345406232514176
    - -0.13119082917000557
    - -0.3134306326660387
    std: 1.4174437867067848
  vae_sha256: 72da38276dceb25045dacfc1a5145c523f18a415b24489992248f0e93858ab05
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
  seed: 31
  wall_time_s: 6596.9
  world_size: 1
  device: cpu
  data:
    vae: models/kitti/vae
    root: data/synth_kitti_mix
    cache: runs/latent_cache_kitti_mix
    segment: models/kitti/segment
    condition: runs/latent_cond_kitti_mix
    val_condition: runs/latent_cond_kitti_mix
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
    - '30'
    - '31'
    - '32'
    - '33'
    - '34'
    - '35'
    val_sequences:
    - '28'
    - '29'
    - '44'
    - '45'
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
  git_revision: 75c9f197043b3dd7a57ebdaef890044790c4cd4c-dirty
  torch: 2.13.0+cpu
  date: '2026-12-20T01:38:42Z'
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
  sha256: fb0e9fa412d2446efaadca97e8364014c0b26191872311278bfe8074b07b69e2

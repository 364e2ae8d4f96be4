stage: lmscnet
spec: kitti
model:
  grid:
  - 256
  - 256
  - 32
  num_classes: 20
  channels:
  - 16
  - 32
  - 48
  - 64
  groups: 8
  head_channels: 4
  head_dilations:
  - 1
  class_weights:
  - 0.05413
  - 0.07408
  - 0.12212
  - 1.0
  - 0.09947
  - 1.0
  - 0.10178
  - 0.12206
  - 1.0
  - 0.06859
  - 0.0759
  - 0.06932
  - 0.09919
  - 0.07293
  - 0.08852
  - 0.06698
  - 0.0823
  - 0.07032
  - 0.096
  - 0.12654
provenance:
  steps: 5568
  seed: 47
  wall_time_s: 3900.5
  world_size: 1
  device: cpu
  data:
    root: data/synth_kitti_thin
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
    augment: true
    crop:
    - 128
    - 128
  train:
    steps: 8000
    batch_size: 2
    lr: 0.0001
    weight_decay: 0.01
    betas:
    - 0.9
    - 0.99
    warmup_steps: 50
    grad_clip: 1.0
    ema_decay: 0.99
    num_workers: 1
    eval_every: 500
    ckpt_every: 100
    log_every: 20
    eval_batches: 10
    max_wall_s: 3900.0
  git_revision: 37a0d6cdf17512ca11b6675c3a9027f1ea327f4c
  torch: 2.13.0+cpu
  date: '2026-12-25T06:50:46Z'
  init_from:
    dir: models/candidates/lmscnet_kitti_owed
    sha256: 17c295ad88eb5acc16f11448d2090f376c71f1b05aa84d38a578f276fe1b38b6
    steps: 5862
    wall_time_s: 4200.4
    data:
      root: data/synth_kitti_thin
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
      augment: true
      crop:
      - 128
      - 128
    init_from:
      dir: models/candidates/lmscnet_kitti_owed
      sha256: 92ee4387d5e375b69d2556a03b6dfc8999d6c11d32905d7e9517a06adab04c72
      steps: 6280
      wall_time_s: 4200.4
      data:
        root: data/synth_kitti_thin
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
        augment: true
        crop:
        - 128
        - 128
      init_from:
        dir: models/kitti/lmscnet
        sha256: d343492fa5cbf2e2907441dc19038f9b4c430501594a9d3a8882eaffad668f25
        steps: 2000
        wall_time_s: 1372.3
        data:
          root: data/synth_kitti_thin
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
          augment: true
          crop:
          - 128
          - 128
        init_from:
          dir: models/kitti/next_lmscnet_thin
          sha256: 080368ce3b8f74067350a1f1daaa40824c68bd500c26b90e2047858ac4cc725d
          steps: 1338
          wall_time_s: 1300.7
          data:
            root: data/synth_kitti_thin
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
            augment: true
            crop:
            - 128
            - 128
          init_from:
            dir: models/kitti/lmscnet
            sha256: 2c5111eacc3f3340329154c90ebf2416c0c2cb01d4125e15946d53047702b522
            steps: 1212
            wall_time_s: 1300.1
            data:
              root: data/synth_kitti_mix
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
              augment: true
              crop:
              - 128
              - 128
            init_from:
              dir: models/kitti/next_lmscnet_more
              sha256: 43c07e70d7b5d158ba7d79995fdd57278c97f57e9de425f1684e43ed72b82a4e
              steps: 3000
              wall_time_s: 4207.7
              data:
                root: data/synth_kitti_mix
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
                augment: true
                crop:
                - 128
                - 128
              init_from:
                dir: models/kitti/next_lmscnet
                sha256: 1c8e7d6d6d31b4e0009e0fc63528f6edb4f53ba6493fe97d97d41ef13671f6d3
                steps: 4200
                wall_time_s: 7874.7
                data:
                  root: data/synth_kitti_mix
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
                  augment: true
                  crop:
                  - 128
                  - 128
                init_from:
                  dir: models/kitti/lmscnet
                  sha256: 962b67818fe552d5e3ebdee34ac174712749e9234fec9ed29a6e21c1fd16aba5
                  steps: 4738
                  wall_time_s: 8059.6
                  data:
                    root: data/synth_kitti_mix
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
                    augment: true
                    crop:
                    - 128
                    - 128
                  init_from:
                    dir: models/kitti/lmscnet
                    sha256: b14fdeb80f2de0cf07d5dc066ab60dc3f3ec9e9c19ccf49a913ae576f18f8a2c
                    steps: 2300
                    wall_time_s: 2622.0
                    data:
                      root: data/synth_kitti_mix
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
                      - '30'
                      - '31'
                      - '32'
                      - '33'
                      - '34'
                      - '35'
                      - '36'
                      - '37'
                      - '38'
                      - '39'
                      - '40'
                      - '41'
                      - '42'
                      - '43'
                      val_sequences:
                      - '28'
                      - '29'
                      - '44'
                      - '45'
                      augment: true
                      crop:
                      - 128
                      - 128
                    init_from:
                      dir: models/kitti/lmscnet
                      sha256: 4dc5acef2b85d506dd06f1f77ed8504ffd7a9e671891b98e9ab4f071d6ac7289
                      steps: 2300
                      wall_time_s: 2981.7
                      data:
                        root: data/synth_kitti_mix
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
                        - '30'
                        - '31'
                        - '32'
                        - '33'
                        - '34'
                        - '35'
                        - '36'
                        - '37'
                        - '38'
                        - '39'
                        - '40'
                        - '41'
                        - '42'
                        - '43'
                        val_sequences:
                        - '28'
                        - '29'
                        - '44'
                        - '45'
                        augment: true
                        crop:
                        - 128
                        - 128
                      init_from:
                        dir: models/kitti/lmscnet
                        sha256: 139b23f614354135755e8101a79fc204cba1e8846ee38f4fd74084a9908ee8c6
                        steps: 2300
                        wall_time_s: 3354.8
                        data:
                          root: data/synth_kitti_mix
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
                          - '30'
                          - '31'
                          - '32'
                          - '33'
                          - '34'
                          - '35'
                          - '36'
                          - '37'
                          - '38'
                          - '39'
                          - '40'
                          - '41'
                          - '42'
                          - '43'
                          val_sequences:
                          - '28'
                          - '29'
                          - '44'
                          - '45'
                          augment: true
                          crop:
                          - 128
                          - 128
                        init_from:
                          dir: models/kitti/lmscnet
                          sha256: 26d97d9771fc3248dabf3429ae72319b723e976bca5dbb2d8874d1eea81a5b4f
                          steps: 2600
                          wall_time_s: 3621.9
                          data:
                            root: data/synth_kitti_mix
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
                            - '30'
                            - '31'
                            - '32'
                            - '33'
                            - '34'
                            - '35'
                            - '36'
                            - '37'
                            - '38'
                            - '39'
                            - '40'
                            - '41'
                            - '42'
                            - '43'
                            val_sequences:
                            - '28'
                            - '29'
                            - '44'
                            - '45'
                            augment: true
                            crop:
                            - 128
                            - 128
                          init_from:
                            dir: models/kitti/lmscnet
                            sha256: e6f634d69dc67df7c0467e4855f4c6c262d472bd15cc1ac9fecc797515b5693d
                            steps: 1300
                            wall_time_s: 1944.7
                            data:
                              root: data/synth_kitti_mix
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
                              - '30'
                              - '31'
                              - '32'
                              - '33'
                              - '34'
                              - '35'
                              - '36'
                              - '37'
                              - '38'
                              - '39'
                              - '40'
                              - '41'
                              - '42'
                              - '43'
                              val_sequences:
                              - '28'
                              - '29'
                              - '44'
                              - '45'
                              augment: true
                              crop:
                              - 128
                              - 128
                            init_from:
                              dir: models/kitti/lmscnet
                              sha256: 7f694a5fa513cf540ac175f0dc8447c27f6daec56ddfd3ba6a218aedf743c8a9
                              steps: 1400
                              wall_time_s: 1808.6
                              data:
                                root: data/synth_kitti_mix
                                train_sequences:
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
                                - '38'
                                - '39'
                                - '40'
                                - '41'
                                - '42'
                                - '43'
                                val_sequences:
                                - '28'
                                - '29'
                                - '44'
                                - '45'
                                augment: true
                                crop:
                                - 128
                                - 128
                              init_from:
                                dir: runs/lmscnet_kitti_streets/model
                                sha256: 4058a8a8791f602630a56ec986e7482a87b504240a7af10a8595321ab595ca1d
                                steps: 2600
                                wall_time_s: 3116.9
                                data:
                                  root: data/synth_kitti_s1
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
                                  - '30'
                                  - '31'
                                  - '32'
                                  - '33'
                                  - '34'
                                  - '35'
                                  - '36'
                                  - '37'
                                  - '38'
                                  - '39'
                                  - '40'
                                  - '41'
                                  - '42'
                                  - '43'
                                  - '44'
                                  - '45'
                                  - '46'
                                  - '47'
                                  - '48'
                                  - '49'
                                  - '50'
                                  - '51'
                                  - '52'
                                  - '53'
                                  - '54'
                                  - '55'
                                  - '56'
                                  - '57'
                                  - '58'
                                  - '59'
                                  - '60'
                                  - '61'
                                  - '62'
                                  - '63'
                                  - '64'
                                  - '65'
                                  - '66'
                                  - '67'
                                  - '68'
                                  - '69'
                                  - '70'
                                  - '71'
                                  - '72'
                                  - '73'
                                  - '74'
                                  - '75'
                                  - '76'
                                  - '77'
                                  - '78'
                                  - '79'
                                  - '80'
                                  - '81'
                                  - '82'
                                  val_sequences:
                                  - '83'
                                  - '84'
                                  - '85'
                                  - '86'
                                  augment: true
                                  crop:
                                  - 128
                                  - 128
                                init_from:
                                  dir: models/kitti/lmscnet
                                  sha256: cc7e943233b82156a2a1feedc2dbbb24d718972a0f5bd1b2db61730a8055828c
                                  steps: 3000
                                  wall_time_s: 4163.5
                                  data:
                                    root: data/synth_kitti_mix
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
                                    - '30'
                                    - '31'
                                    - '32'
                                    - '33'
                                    - '34'
                                    - '35'
                                    - '36'
                                    - '37'
                                    - '38'
                                    - '39'
                                    - '40'
                                    - '41'
                                    - '42'
                                    - '43'
                                    val_sequences:
                                    - '28'
                                    - '29'
                                    - '44'
                                    - '45'
                                    augment: true
                                    crop:
                                    - 128
                                    - 128
                                  init_from:
                                    dir: models/kitti/lmscnet
                                    sha256: afd02649e9f56213ff14a23a228f9c83a32a4db988f5a2c9a341a25beb01181f
                                    steps: 800
                                    wall_time_s: 1076.4
                                    data:
                                      root: data/synth_kitti_hdl64e_more
                                      train_sequences:
                                      - '30'
                                      - '31'
                                      - '32'
                                      - '33'
                                      - '34'
                                      - '35'
                                      - '36'
                                      - '37'
                                      - '38'
                                      - '39'
                                      - '40'
                                      - '41'
                                      - '42'
                                      - '43'
                                      val_sequences:
                                      - '44'
                                      - '45'
                                      augment: true
                                      crop:
                                      - 128
                                      - 128
                                    init_from:
                                      dir: runs/lmscnet_kitti_hdl64e/model
                                      sha256: de24f7fd78256374b70c17f14eba6413ad0dd2da7387beb64a6c32ce883e9614
                                      steps: 3400
                                      wall_time_s: 4270.6
                                      data:
                                        root: data/synth_kitti_hdl64e_train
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
                                        augment: true
                                        crop:
                                        - 128
                                        - 128
                                      init_from:
                                        dir: models/kitti/lmscnet
                                        sha256: 71cd1c3168214e514d150b4f4780293459de60c8d143a9ec23df24a0b1a34f0a
                                        steps: 700
                                        wall_time_s: 837.8
                                        data:
                                          root: data/synth_kitti_more
                                          train_sequences:
                                          - '30'
                                          - '31'
                                          - '32'
                                          - '33'
                                          - '34'
                                          - '35'
                                          - '36'
                                          - '37'
                                          - '38'
                                          - '39'
                                          - '40'
                                          - '41'
                                          - '42'
                                          - '43'
                                          - '44'
                                          - '45'
                                          - '46'
                                          - '47'
                                          - '48'
                                          - '49'
                                          - '50'
                                          - '51'
                                          - '52'
                                          - '53'
                                          - '54'
                                          - '55'
                                          - '56'
                                          - '57'
                                          val_sequences:
                                          - '58'
                                          - '59'
                                          augment: true
                                          crop:
                                          - 128
                                          - 128
                                        init_from:
                                          dir: models/kitti/lmscnet
                                          sha256: 358934b9c42b5a9615168d7c10a6231dc14f05205b13be82c4ac07743f6768c3
                                          steps: 2000
                                          wall_time_s: 3533.0
                                          data:
                                            root: data/synth_kitti_more
                                            train_sequences:
                                            - '30'
                                            - '31'
                                            - '32'
                                            - '33'
                                            - '34'
                                            - '35'
                                            - '36'
                                            - '37'
                                            - '38'
                                            - '39'
                                            - '40'
                                            - '41'
                                            - '42'
                                            - '43'
                                            - '44'
                                            - '45'
                                            - '46'
                                            - '47'
                                            - '48'
                                            - '49'
                                            - '50'
                                            - '51'
                                            - '52'
                                            - '53'
                                            - '54'
                                            - '55'
                                            - '56'
                                            - '57'
                                            val_sequences:
                                            - '58'
                                            - '59'
                                            augment: true
                                            crop:
                                            - 128
                                            - 128
                                          init_from:
                                            dir: models/kitti/lmscnet
                                            sha256: 8acfd53936d5fcd6008132d655da0c3ce77bab6eed618bf21bfb936fc416e2e4
                                            steps: 2000
                                            wall_time_s: 3050.6
                                            data:
                                              root: data/synth_kitti_train
                                              train_sequences:
                                              - '00'
                                              - '01'
                                              - '02'
                                              - '03'
                                              - '04'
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
                                              - '05'
                                              augment: true
                                              crop:
                                              - 128
                                              - 128
                                            init_from:
                                              dir: models/kitti/lmscnet
                                              sha256: f77a1f20375b35d74792d5551c612d424f9d843f2c8eff6650d640da1e347e29
                                              steps: 1500
                                              wall_time_s: 1903.7
                                              data:
                                                root: data/synth_kitti_train
                                                train_sequences:
                                                - '00'
                                                - '01'
                                                - '02'
                                                - '03'
                                                - '04'
                                                val_sequences:
                                                - '05'
                                                augment: true
                                                crop:
                                                - 128
                                                - 128
                                              init_from:
                                                dir: models/kitti/lmscnet
                                                sha256: d74d31765e557fc3075e131edc5f220a2c0e43bfcf0a14dc7121601f4bf8e3ba
                                                steps: 1500
                                                wall_time_s: 1807.4
                                                data:
                                                  root: data/synth_kitti_train
                                                  train_sequences:
                                                  - '00'
                                                  - '01'
                                                  - '02'
                                                  - '03'
                                                  - '04'
                                                  val_sequences:
                                                  - '05'
                                                  augment: true
                                                  crop:
                                                  - 128
                                                  - 128
                                                init_from:
                                                  dir: models/kitti/lmscnet
                                                  sha256: d6e3f4a1ec9480c7e1f52a8b8bad0c7e958afe9eae969702bfbecbbc0bef0db3
                                                  steps: 1600
                                                  wall_time_s: 1149.0
                                                  data:
                                                    root: data/synth_kitti_train
                                                    train_sequences:
                                                    - '00'
                                                    - '01'
                                                    - '02'
                                                    - '03'
                                                    - '04'
                                                    val_sequences:
                                                    - '05'
                                                    augment: true
                                                    crop:
                                                    - 128
                                                    - 128
                                                  init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 5304fb1c9dc7e3d41c3801767f85348040607dbd090e2f95f568161ce457d8a1

stage: refine
spec: kitti
model:
  grid:
  - 256
  - 256
  - 32
  num_classes: 20
  embed: 4
  squeeze: 32
  channels:
  - 16
  - 32
  - 48
  - 64
  groups: 8
  head_channels: 4
  reach: 2
  prior: 4.0
  threshold: 0.5
  evidence: 0
  mirror: false
  upstream:
    vae: 77936aeb08d6d57b4bc56e47f4e247f799972f178f8fc76b340ab9c8251e7789
    structure: 5bceddbaee934c34df4cdf557f5e8b00ed238da575f4e2ba216c5db549f9df47
    latent: a91d98d76bea6ce75338eb61a501e6bd8d54ba2ce4c0b489625e8803c9d294ad
    segment: 1c8e7d6d6d31b4e0009e0fc63528f6edb4f53ba6493fe97d97d41ef13671f6d3
    front_end_fill: 'true'
  class_weights:
  - 0.05947
  - 0.07429
  - 0.12326
  - 1.0
  - 0.09983
  - 1.0
  - 0.10234
  - 0.12239
  - 1.0
  - 0.06862
  - 0.07593
  - 0.06938
  - 0.0992
  - 0.07319
  - 0.08857
  - 0.06715
  - 0.08257
  - 0.07036
  - 0.09659
  - 0.12686
provenance:
  steps: 1500
  seed: 44
  wall_time_s: 676.2
  world_size: 1
  device: cpu
  data:
    model: runs/kitti_deep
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
    cache: runs/refine_cache_kitti_deep
    val_cache: runs/refine_cache_kitti_deep
    augment: true
    keep_weight: 0.05
    crop:
    - 128
    - 128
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
    num_workers: 0
    eval_every: 500
    ckpt_every: 100
    log_every: 20
    eval_batches: 10
    max_wall_s: null
  git_revision: acc540a5f4503aae2539a4833dde9f32f1915e1d
  torch: 2.13.0+cpu
  date: '2026-12-25T06:34:42Z'
  init_from:
    dir: models/kitti/refine
    sha256: ed5efa94806f7a5db0664f3b6375c6687047263cb9e94f81e74d295bea364b8f
    steps: 1500
    wall_time_s: 752.3
    data:
      model: runs/kitti_next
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
      cache: runs/refine_cache_kitti_next
      val_cache: runs/refine_cache_kitti_next
      augment: true
      keep_weight: 0.05
      crop:
      - 128
      - 128
    init_from:
      dir: models/kitti/refine
      sha256: 5ffaef57f809af01433d7722161c98559894cf7fd6ecb769e775af669827dd5b
      steps: 1500
      wall_time_s: 914.5
      data:
        model: models/kitti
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
        cache: runs/refine_cache_kitti_thin
        val_cache: runs/refine_cache_kitti_thin
        augment: true
        keep_weight: 0.05
        crop:
        - 128
        - 128
      init_from:
        dir: models/kitti/refine
        sha256: 8e9f9818a08aeae8cb63cbded24ed77c9e23626d8c6cb96e452fd0f9111b9664
        steps: 1500
        wall_time_s: 917.4
        data:
          model: models/kitti/next_fill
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
          cache: runs/refine_cache_kitti_fill_keep
          val_cache: runs/refine_cache_kitti_fill_keep
          augment: true
          keep_weight: 0.05
          crop:
          - 128
          - 128
        init_from:
          dir: models/kitti/next_lmsfe/refine
          sha256: 1725cca71728798bc623a01ef3e668da55c2596916a8ae515426ad232fc6e777
          steps: 3000
          wall_time_s: 1504.1
          data:
            model: models/kitti/next_lmsfe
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
            cache: runs/refine_cache_kitti_lmsfe
            val_cache: runs/refine_cache_kitti_lmsfe
            augment: true
            keep_weight: 0.05
            crop:
            - 128
            - 128
          init_from:
            dir: models/kitti/refine
            sha256: e8046dde4d656224930946b0f412bc1e9b299f7723bfc413f861d65f996b9476
            steps: 3000
            wall_time_s: 1420.5
            data:
              model: runs/kitti_next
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
              cache: runs/refine_cache_kitti_decoder
              val_cache: runs/refine_cache_kitti_decoder
              augment: true
              keep_weight: 0.05
              crop:
              - 128
              - 128
            init_from:
              dir: models/kitti/refine
              sha256: 10b86b8a3a9cf1a35aba0fa21c3eba451b229783952b6721a082b930e45326d3
              steps: 4000
              wall_time_s: 1634.7
              data:
                model: models/kitti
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
                cache: runs/refine_cache_kitti_evidence
                val_cache: runs/refine_cache_kitti_evidence
                augment: true
                keep_weight: 0.05
                crop:
                - 128
                - 128
              init_from:
                dir: models/kitti/refine
                sha256: cb1c92c786a8528d5b29794ada5b893d19d6b6d831aa4113ba5a6ac7171b242e
                steps: 4000
                wall_time_s: 2263.6
                data:
                  model: models/kitti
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
                  cache: runs/refine_cache_kitti_evidence
                  val_cache: runs/refine_cache_kitti_evidence
                  augment: true
                  keep_weight: 0.05
                  crop:
                  - 128
                  - 128
                init_from:
                  dir: models/kitti/refine
                  sha256: ef95592fb939438cf301815b4bcab98295f0527af537983e80ed1d8d52e5b394
                  steps: 4000
                  wall_time_s: 1635.6
                  data:
                    model: models/kitti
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
                    cache: runs/refine_cache_kitti_evidence
                    val_cache: runs/refine_cache_kitti_evidence
                    augment: true
                    keep_weight: 0.05
                    crop:
                    - 128
                    - 128
                  init_from:
                    dir: models/kitti/refine
                    sha256: 5c54374c12ffc55ece0c22dba3a5d4d374fbfee4da0cef50733643ebb52ef52f
                    steps: 4000
                    wall_time_s: 2141.1
                    data:
                      model: models/kitti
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
                      cache: runs/refine_cache_kitti_evidence
                      val_cache: runs/refine_cache_kitti_evidence
                      augment: true
                      keep_weight: 0.05
                      crop:
                      - 128
                      - 128
                    init_from:
                      dir: models/kitti/refine
                      sha256: 420edd8b28bdc404c059eb0e666a4c33aceb4b5064a18779c296c0fbce80b6d2
                      steps: 3000
                      wall_time_s: 1788.1
                      data:
                        model: models/kitti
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
                        cache: runs/refine_cache_kitti_evidence
                        val_cache: runs/refine_cache_kitti_evidence
                        augment: true
                        keep_weight: 0.05
                        crop:
                        - 128
                        - 128
                      init_from:
                        dir: models/kitti/refine
                        sha256: 65b1a3b481ba4f30cb4d7cbffac5d571bfb2ac620910c3b46ca05a1ad6a48718
                        steps: 6000
                        wall_time_s: 2836.9
                        data:
                          model: models/kitti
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
                          cache: runs/refine_cache_kitti_mix
                          val_cache: runs/refine_cache_kitti_mix
                          augment: true
                          keep_weight: 0.05
                          crop:
                          - 128
                          - 128
                        init_from:
                          dir: models/kitti/refine
                          sha256: 6cd88c2706a306d63f5af167ed0be7c69358d1174e882497be925b66eccaf706
                          steps: 2000
                          wall_time_s: 900.2
                          data:
                            model: models/kitti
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
                            cache: runs/refine_cache_kitti_hdl64e_more
                            val_cache: runs/refine_cache_kitti_hdl64e_more
                            augment: true
                            keep_weight: 0.05
                            crop:
                            - 128
                            - 128
                          init_from:
                            dir: runs/refine_kitti_keep_shipped
                            sha256: 6d671ebe02c64acd589f900d59f36218e8132879cee8a706090b8ad25d874c9e
                            steps: 3000
                            wall_time_s: 1459.5
                            data:
                              model: models/kitti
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
                              cache: runs/refine_cache_kitti_more
                              val_cache: runs/refine_cache_kitti_more
                              augment: true
                              keep_weight: 0.05
                              crop:
                              - 128
                              - 128
                            init_from:
                              dir: models/kitti/refine
                              sha256: a7c9a1e407f39331d20b9f08720cf45a5e8845a4cd36f388758e22a78a385f24
                              steps: 6000
                              wall_time_s: 2534.7
                              data:
                                model: models/kitti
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
                                cache: runs/refine_cache_kitti_more
                                val_cache: runs/refine_cache_kitti_more
                                augment: true
                                crop:
                                - 128
                                - 128
                              init_from: null
format_version: 1
weights:
  file: model.safetensors
  sha256: 278e0cabf1f706af26d5ee2fb5a246bbe77496bced74d2f89b886b61ba0b77c8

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
  groups: 8
  head_channels: 4
  reach: 2
  prior: 4.0
  threshold: 0.5
  evidence: 0
  mirror: false
  upstream:
    vae: 72da38276dceb25045dacfc1a5145c523f18a415b24489992248f0e93858ab05
    structure: bb5877b53519bf256dfae9ed8c97861b7501bdbc9620954f9b18d0557f852d36
    latent: e3c474abedc6ec6b62045a36c8e2f1b9724008057febd7ce72c977c1d4ffde5d
    segment: 1c13b34ae601c30905d78491be9f378c9b2d176c38641f0fe6d535a5408a6648
    carving_margin: grazing
  class_weights:
  - 0.06811
  - 0.11557
  - 0.12192
  - 1.0
  - 1.0
  - 1.0
  - 0.15948
  - 1.0
  - 1.0
  - 0.08169
  - 0.13081
  - 0.08568
  - 0.10581
  - 0.08033
  - 0.11042
  - 0.09743
  - 0.13965
  - 0.07109
  - 0.12926
  - 1.0
provenance:
  steps: 3000
  seed: 29
  wall_time_s: 1066.7
  world_size: 1
  device: cpu
  data:
    model: runs/ring32_next
    root: data/synth_kitti_yard_head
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
    val_sequences:
    - '14'
    - '15'
    cache: runs/refine_cache_yard_ring32_stage2
    val_cache: runs/refine_cache_yard_ring32_stage2
    augment: true
    keep_weight: 0.05
    crop:
    - 128
    - 128
  train:
    steps: 3000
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
  git_revision: 08de189abf3d1e87339573162d9eb2c828af94ca
  torch: 2.13.0+cpu
  date: '2026-12-19T22:38:09Z'
  init_from:
    dir: models/ring32/refine
    sha256: 0c3db71c67212ec6fba017ee2076e96694a4aefcf52c00fb2b44d1c32a14fab4
    steps: 3000
    wall_time_s: 876.3
    data:
      model: runs/ring32_grazing_s1
      root: data/synth_kitti_yard_head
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
      val_sequences:
      - '14'
      - '15'
      cache: runs/refine_cache_yard_ring32_grazing_s1
      val_cache: runs/refine_cache_yard_ring32_grazing_s1
      augment: true
      keep_weight: 0.05
      crop:
      - 128
      - 128
    init_from:
      dir: models/ring32/refine
      sha256: c09ceae3449ccbace6907d2b64c63289913f091b95925e72887fec04e45da953
      steps: 3000
      wall_time_s: 894.5
      data:
        model: runs/ring32_grazing
        root: data/synth_kitti_yard_head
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
        val_sequences:
        - '14'
        - '15'
        cache: runs/refine_cache_yard_ring32_grazing
        val_cache: runs/refine_cache_yard_ring32_grazing
        augment: true
        keep_weight: 0.05
        crop:
        - 128
        - 128
      init_from:
        dir: models/ring32/refine
        sha256: 7895fe83a9542c61f4bd77a020b47c331f7970f991f34e05e9c7345ccc966e15
        steps: 3000
        wall_time_s: 1363.1
        data:
          model: runs/ring32
          root: data/synth_kitti_yard_head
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
          val_sequences:
          - '14'
          - '15'
          cache: runs/refine_cache_yard_ring32
          val_cache: runs/refine_cache_yard_ring32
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
  sha256: 732b5ae590735abe18bcf1a22c172ab2c86b7a2ac6e12957427c37d8802c1e1d

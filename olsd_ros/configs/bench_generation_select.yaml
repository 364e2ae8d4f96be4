# The sweep that chose each model dir's generation steps (defaults.yaml generation_*_steps): generated scenes
# against the checkpoint-choice scenes (seed 700), never the bench's held-out ones.
#   olsd bench --config olsd_ros/configs/bench_generation_select.yaml --out runs/bench_generation_select --extras-only
# Data:
#   olsd synth --preset kitti --seed 700 --sequences 2 --frames 20 --gt-every 5 --out data/synth_kitti_select
#   olsd synth --preset indoor --seed 700 --sequences 2 --frames 20 --gt-every 5 --out data/synth_indoor_select
seed: 0
threads: 1
default: default
quality: default
steps_sweep: []            # no evaluation jobs here: --extras-only
sweep_frames: 1
settings:
  default: {structure_steps: 0, latent_steps: 0}
scenes:
  kitti:
    models: models/kitti
    data: data/synth_kitti_select
    sequences: ["00", "01"]
    generation: {samples: 8, steps: [[1, 1], [10, 10], [50, 50], [100, 100], [200, 200]]}
  indoor:
    models: models/indoor
    data: data/synth_indoor_select
    sequences: ["00", "01"]
    generation: {samples: 8, steps: [[3, 3], [10, 10], [50, 50], [100, 100]]}

# `olsd bench --config olsd_ros/configs/bench.yaml --out runs/bench`: the benchmark of docs/benchmark.md.
# Held-out data (seed 900) was never used in training (seed 100); see models/*/README.md.
seed: 0
threads: 2                 # torch threads of each evaluation job: the whole 2-core machine, as the node uses it
default: default           # the setting the node ships with (launch_configs/completion.yaml)
quality: quality
settings:
  default: {structure_steps: 0, latent_steps: 0}    # each model dir's defaults.yaml (kitti 1 + 1, indoor 3 + 3)
  quality: {structure_steps: 20, latent_steps: 20}
steps_sweep: [1, 2, 3, 5, 10, 20]   # DDIM steps of both stages (1: the one-step x0 estimate)
samples_sweep: [1, 4]          # completions per scan at the default setting (the node's num_samples, uncertainty)
sweep_frames: 2                # GT frames per held-out sequence in the sweeps
scenes:
  kitti:
    models: models/kitti
    # thin-solid truth since 2026-12-22 (the shipped head is trained on it; the widened truth's poles are twice
    # as wide as the real sample's: olsd_ros/synth/truth.py, the kitti card)
    data: data/synth_kitti_val_thin     # olsd synth --preset kitti --seed 900 --sequences 3 --frames 20 --gt-every 5 --thin-truth overlap
    sequences: ["00", "01", "02"]
    # steps: the model dir's generation default (0, 0) and the completion's 1 + 1 (the benches before 2026-12-19)
    generation: {samples: 8, floor_root: data/synth_kitti_train, floor_sequences: ["05"], floor_count: 8,
                 steps: [[0, 0], [1, 1]]}
  indoor:
    models: models/indoor
    data: data/synth_indoor_val         # olsd synth --preset indoor --seed 900 --sequences 3 --frames 20 --gt-every 5
    sequences: ["00", "01", "02"]
    generation: {samples: 8, floor_root: data/synth_indoor_train, floor_sequences: ["11"], floor_count: 8,
                 steps: [[0, 0], [3, 3]]}
real:
  scene: kitti
  sequence: ../shared/data/semantickitti_mini/sequences/00   # real HDL-64E scans, no voxel GT: accumulated
  # K of the windows i-K..i+K: 9 takes all ten scans of the sample (the headline group "real"); 2 is the window
  # of the benches before 2026-12-18 (group "real, accumulate 2"). The truth check below measures how far each
  # is from the truth: the narrow window leaves most unseen surfaces out and rates the scan alone too high.
  accumulate: [9, 2]
truth_check:               # held-out synthetic streets of the real-like sensor: voxel truth vs accumulated truth
  scene: kitti
  data: data/synth_kitti_hdl64e_val_thin   # olsd synth --preset kitti --sensor hdl64e_kitti --seed 900 --sequences 3 --frames 20 --gt-every 5 --thin-truth overlap
  sequences: ["00", "01", "02"]
  accumulate: [9, 2]
  frames: 10               # scans per sequence scored against accumulated truth (the voxel truth: frames 0, 5, 10, 15)

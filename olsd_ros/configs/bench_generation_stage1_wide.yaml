# The choice of a kitti stage 1 for generation on three times the scenes of bench_generation_stage1.yaml: 24
# generated scenes against the 24 checkpoint-choice scenes of seed 700 (sequences 00-05), no floor (it does not
# depend on stage 1). With 8 against 8, the candidates' MMD^2 / KID moved within a band that one set's draw
# spans; this is the judgement that can tell them apart. Data (00-01 are bench_generation_select.yaml's):
#   olsd synth --preset kitti --seed 700 --sequences 2 --frames 20 --gt-every 5 --out data/synth_kitti_select
#   olsd synth --preset kitti --seed 700 --first 2 --sequences 4 --frames 20 --gt-every 5 --out data/synth_kitti_select
# Runs as bench_generation_stage1.yaml (--extras-only, --models kitti=DIR).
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
    sequences: ["00", "01", "02", "03", "04", "05"]
    generation: {samples: 24, steps: [[0, 0]]}

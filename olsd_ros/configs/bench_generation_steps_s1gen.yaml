# Stage 1's DDIM steps for generation, measured again on the stage 1 shipped at the nineteenth stop (trained for
# generation; the 100 + 100 of defaults.yaml were chosen on the stage 1 before it, bench_generation_select.yaml):
# 24 generated scenes per setting against the 24 choice scenes of bench_generation_stage1_wide.yaml (its data
# header), stage 2's steps held at 100.
#   olsd bench --config olsd_ros/configs/bench_generation_steps_s1gen.yaml --out runs/bench_gen_steps --extras-only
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
    generation: {samples: 24, steps: [[50, 100], [100, 100], [200, 100]]}

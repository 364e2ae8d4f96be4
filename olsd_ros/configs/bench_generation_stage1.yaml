# The choice of a kitti stage 1 for generation (models/candidates/structure_kitti_gen, or a run's model dir):
# generated scenes at the model dir's generation steps against the checkpoint-choice scenes (seed 700), never
# the bench's held-out ones; with the real floor and stage 2 alone on the floor scenes' true structures (the same
# for every stage 1).
#   olsd bench --config olsd_ros/configs/bench_generation_stage1.yaml --out runs/bench_gen_s1_shipped --extras-only
#   mkdir -p runs/kitti_s1gen && cp models/kitti/defaults.yaml runs/kitti_s1gen/ && printf '%s\n' \
#     'vae: ../../models/kitti/vae' 'structure: ../../models/candidates/structure_kitti_gen' \
#     'latent: ../../models/kitti/latent' 'segment: ../../models/kitti/segment' > runs/kitti_s1gen/stages.yaml
#   olsd bench --config olsd_ros/configs/bench_generation_stage1.yaml --out runs/bench_gen_s1_candidate \
#     --extras-only --models kitti=runs/kitti_s1gen
# Data: data/synth_kitti_select of bench_generation_select.yaml; the floor: data/synth_kitti_train 05 (stage 1's
# validation street).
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
    generation: {samples: 8, steps: [[0, 0]], floor_root: data/synth_kitti_train, floor_sequences: ["05"],
                 floor_count: 8}

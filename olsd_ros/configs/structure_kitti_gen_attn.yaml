# stage 1 for generation with self-attention over the lowest level's cells (model.attention; 8 x 8 x 4 cells of
# 64 channels between the two middle blocks): the convolutions of the 16/32/64 U-Net see a few coarse cells, and
# its unconditional samples are scattered blobs where the true structures have building blocks and rows of crowns
# that run through the scene. Started from the committed part 2 of structure_kitti_gen_long.yaml (the block's zero
# output projection leaves that model's output unchanged at the start; StructureUNet.optional_keys), same data
# (structure_kitti_gen.yaml's header writes it), so it is a branch beside part 3 of the plain U-Net:
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen_attn.yaml \
#     --init-from models/candidates/structure_kitti_gen
# Judged like the parts: bench_generation_stage1.yaml with `structure: ../structure_kitti_gen_attn/model`.
# Seventeenth stop: 4000 steps, 4340 s; dropped-condition MSE at t = 750 0.2618 at the end (part 2's), generation
# on the choice scenes part 2's figures: not kept, weights not committed (models/candidates/README.md).
stage: structure
spec: kitti
seed: 20
device: auto
threads: 1
out: runs/structure_kitti_gen_attn
data:
  root: data/synth_kitti_s1gen
  train_sequences: ["00", "01", "02", "03", "04", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29", "30", "31", "32", "33", "34", "35", "100", "101", "102", "103", "104", "105", "106", "107", "108", "109", "110", "111", "112", "113", "114", "115", "116", "117", "118", "119", "120", "121", "122", "123", "124", "125", "126", "127", "128", "129", "130", "131", "132", "133", "134", "135", "136", "137", "138", "139", "140", "141", "142", "143", "144", "145", "146", "147", "148", "149", "150", "151", "152", "153", "154", "155", "156", "157", "158", "159", "160", "161", "162", "163", "164", "165", "166", "167", "168", "169", "170", "171", "172", "173", "174", "175", "176", "177", "178", "179", "180", "181", "182", "183", "184", "185", "186", "187", "188", "189", "190", "191", "192", "193", "194", "195", "196", "197", "198", "199"]
  val_sequences: ["05"]
  augment: true
model:
  channels: [16, 32, 64]
  blocks_per_level: 1
  groups: 8
  dropout: 0.1
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  spacing: trailing
  clip: 1.0
  condition: [hit, free, unknown, points, fill, fill_low, column_min, column_max, height]
  cond_dropout: 0.5
  attention: true
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 4000
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 25
  eval_batches: 3
  max_wall_s: 5400                # this session's budget for it: stop there (evaluated, saved, exported)

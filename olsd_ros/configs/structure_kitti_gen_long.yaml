# stage 1 for generation, continued for much longer: the tenth stop's 2400-step run (structure_kitti_gen.yaml,
# condition dropped for half the samples, 136 streets) left its unconditional samples scattered blobs where the
# true structures have closed building blocks and rows of crowns, with the dropped-condition MSE still falling
# (0.278 -> 0.264 at t = 750). The same model and data continued in parts that fit a session (runs/ does not
# survive a machine, so each part starts from the committed weights of the one before, fresh optimizer, its own
# warmup and cosine). Part 6 shipped as models/kitti/structure at the nineteenth stop (it was
# models/candidates/structure_kitti_gen until then; models/candidates/README.md has the parts' record):
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen_long.yaml \
#     --init-from models/kitti/structure --seed SEED       # part N: seed 10 + N (part 2: 12; part 8: 18)
#   then runs/structure_kitti_gen_long/metrics.jsonl is metrics_partN.jsonl; a part that is ahead ships only
#   with the kitti head retrained on its completions (refine_kitti_next.yaml)
# (part 1 is structure_kitti_gen.yaml's run itself; data: that file's header.)
# Judged by the bench's generation extras on the choice scenes (bench_generation_stage1.yaml, --models) and by
# the completion on validation before it could ship.
stage: structure
spec: kitti
seed: 12
device: auto
threads: 1
out: runs/structure_kitti_gen_long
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
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 2000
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
  max_wall_s: 2400                # a part's budget in a session: stop there (evaluated, saved, exported)

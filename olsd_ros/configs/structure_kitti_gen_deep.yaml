# stage 1 for generation, one residual block more per U-Net level (twentieth stop). The long run's parts
# (structure_kitti_gen_long.yaml) left the unconditional samples short of the true structures' closed building
# blocks: the generated coarse grids have crowns but few hollow rectangles, 20% tall columns (>= 8 of 16 cells)
# against the choice scenes' 29%, with the denoising loss flat over parts 5-7. This run grows the shipped stage 1
# (part 6) to two blocks per level: each new block starts as the identity (StructureUNet.optional_keys), so step 0
# is the shipped model, and continues it with the condition dropped for half the samples on 220 streets:
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen_deep.yaml --init-from models/kitti/structure
# Data (data/synth_kitti_s1deep: links; validation street 05 as the long run's):
#   olsd synth --preset kitti --seed 150 --sequences 100 --frames 1 --gt-every 1 --out data/synth_kitti_streets150
#   olsd synth --preset kitti --seed 151 --sequences 100 --frames 1 --gt-every 1 --out data/synth_kitti_streets151
#   (data/synth_kitti_train: the floor street 05; data/synth_kitti_thin: refine_kitti_thin.yaml's header)
#   mkdir -p data/synth_kitti_s1deep/sequences && cd data/synth_kitti_s1deep/sequences
#   ln -sfn ../../synth_kitti_train/sequences/05 05
#   for i in $(seq -w 0 99); do ln -sfn ../../synth_kitti_streets150/sequences/$i 1$i; done
#   for i in $(seq -w 0 99); do ln -sfn ../../synth_kitti_streets151/sequences/$i 2$i; done
#   for i in $(seq -w 0 13) 30 31 32 33 34 35; do ln -sfn ../../synth_kitti_thin/sequences/$i 3$i; done
# Judged as the long run's parts: bench_generation_stage1_wide.yaml (--models, a dir with this as structure),
# then the completion on validation before it could ship.
stage: structure
spec: kitti
seed: 21
device: auto
threads: 1
out: runs/structure_kitti_gen_deep
data:
  root: data/synth_kitti_s1deep
  train_sequences: ["100", "101", "102", "103", "104", "105", "106", "107", "108", "109", "110", "111", "112", "113", "114", "115", "116", "117", "118", "119", "120", "121", "122", "123", "124", "125", "126", "127", "128", "129", "130", "131", "132", "133", "134", "135", "136", "137", "138", "139", "140", "141", "142", "143", "144", "145", "146", "147", "148", "149", "150", "151", "152", "153", "154", "155", "156", "157", "158", "159", "160", "161", "162", "163", "164", "165", "166", "167", "168", "169", "170", "171", "172", "173", "174", "175", "176", "177", "178", "179", "180", "181", "182", "183", "184", "185", "186", "187", "188", "189", "190", "191", "192", "193", "194", "195", "196", "197", "198", "199", "200", "201", "202", "203", "204", "205", "206", "207", "208", "209", "210", "211", "212", "213", "214", "215", "216", "217", "218", "219", "220", "221", "222", "223", "224", "225", "226", "227", "228", "229", "230", "231", "232", "233", "234", "235", "236", "237", "238", "239", "240", "241", "242", "243", "244", "245", "246", "247", "248", "249", "250", "251", "252", "253", "254", "255", "256", "257", "258", "259", "260", "261", "262", "263", "264", "265", "266", "267", "268", "269", "270", "271", "272", "273", "274", "275", "276", "277", "278", "279", "280", "281", "282", "283", "284", "285", "286", "287", "288", "289", "290", "291", "292", "293", "294", "295", "296", "297", "298", "299", "300", "301", "302", "303", "304", "305", "306", "307", "308", "309", "310", "311", "312", "313", "330", "331", "332", "333", "334", "335"]
  val_sequences: ["05"]
  augment: true
model:
  channels: [16, 32, 64]
  blocks_per_level: 2                # the shipped stage 1 has 1; the second starts as the identity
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
  steps: 5000                     # about 1 step/s on one thread: ~85 min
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
  max_wall_s: 5400                # a part's budget in a session: stop there (evaluated, saved, exported)

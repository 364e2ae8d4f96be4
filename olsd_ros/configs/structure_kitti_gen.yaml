# The shipped stage 1 (structure_kitti_cond_more.yaml, third run) continued for generation. Its unconditional
# samples are what limits generation (2026-12-20: stage 2 and the decoder on the true coarse structures of 8 real
# scenes score MMD^2 0.407 / KID 13.8 against the held-out scenes, below the real-vs-real floor 0.566 / 46.5; on
# stage 1's own samples 0.788 / 470): it had trained that mode on 15% of its samples, of 29 streets. This run drops
# the condition for half the samples and sees 136 streets. Tenth stop: no clear generation gain, not shipped (model card).
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen.yaml --init-from models/kitti/structure
#   olsd train structure --config olsd_ros/configs/structure_kitti_gen.yaml --resume      # to continue
# Data (data/synth_kitti_s1gen: links; 136 streets, 450 ground-truth frames):
#   00-29: data/synth_kitti_train of structure_kitti_cond_more.yaml (290 frames of 29 streets; 05 is validation)
#   30-35: data/synth_kitti_hdl64e_more of latent_kitti_mix.yaml (60 frames of 6 more streets, the real-like sensor)
#   100-199: one frame of each of 100 more streets,
#     olsd synth --preset kitti --seed 150 --sequences 100 --frames 1 --gt-every 1 --out data/synth_kitti_streets150
#   mkdir -p data/synth_kitti_s1gen/sequences && cd data/synth_kitti_s1gen/sequences
#   for i in $(seq -w 0 29); do ln -sfn ../../synth_kitti_train/sequences/$i $i; done
#   for i in 30 31 32 33 34 35; do ln -sfn ../../synth_kitti_hdl64e_more/sequences/$i $i; done
#   for i in $(seq -w 0 99); do ln -sfn ../../synth_kitti_streets150/sequences/$i 1$i; done
stage: structure
spec: kitti
seed: 11
device: auto
threads: 1
out: runs/structure_kitti_gen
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
  steps: 2400
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 400
  ckpt_every: 100
  log_every: 25
  eval_batches: 3
  max_wall_s: 3600                # the session's time: stop there (evaluated, saved, exported) if 2400 steps take longer

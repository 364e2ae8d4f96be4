# Not shipped (models/kitti/README.md: coarse IoU 0.565 -> 0.593 on validation, but the refinement head on its
# completions gained nothing, 66.2 / 22.4 before and at best 66.1 / 22.3 after). Kept as the record of the run.
# The shipped stage 1 (structure_kitti_cond_more.yaml, 30 streets) continued on 53 streets of both sensors and the
# residential preset (issue 11: the true coarse structure adds 2.2 IoU; 14 streets of one sensor overfit):
#   olsd train structure --config olsd_ros/configs/structure_kitti_streets.yaml --init-from models/kitti/structure
# Data: one folder of links (names do not collide); the first three are in the configs of the shipped stages:
#   olsd synth --preset kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_train
#   olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_hdl64e_train
#   olsd synth --preset kitti --sensor hdl64e_kitti --residential 0.5 --seed 300 --sequences 30 --frames 20 --gt-every 2 \
#     --out data/synth_kitti_res_train
#   olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --first 30 --sequences 16 --frames 20 --gt-every 2 \
#     --out data/synth_kitti_hdl64e_more
#   mkdir -p data/synth_kitti_s1/sequences && cd data/synth_kitti_s1/sequences && \
#     for i in $(seq -w 0 29); do ln -s ../../synth_kitti_train/sequences/$i $i; done && \
#     for i in $(seq 0 29); do ln -s ../../synth_kitti_hdl64e_train/sequences/$(printf %02d $i) $((30+i)); done && \
#     for i in $(seq 0 14); do ln -s ../../synth_kitti_res_train/sequences/$(printf %02d $i) $((60+i)); done && \
#     for i in $(seq 30 37); do ln -s ../../synth_kitti_hdl64e_more/sequences/$i $((45+i)); done && \
#     for i in 28 29; do ln -s ../../synth_kitti_res_train/sequences/$i $((55+i)); done && \
#     for i in 44 45; do ln -s ../../synth_kitti_hdl64e_more/sequences/$i $((41+i)); done
#   (train 00-82: streets 00-29 of seed 100 with both sensors, residential streets 00-14 of seed 300 and real-like
#   streets 30-37, 53 streets, 820 pairs; val 83-86: the refinement head's validation streets, which no stage trains on.
#   The head's other streets, residential 15-27 and 38-43, stay unseen by stage 1.)
stage: structure
spec: kitti
seed: 7
device: auto
threads: 1
out: runs/structure_kitti_streets
data:
  root: data/synth_kitti_s1
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43", "44", "45", "46", "47", "48", "49", "50", "51", "52", "53", "54", "55", "56", "57", "58", "59", "60", "61", "62", "63", "64", "65", "66", "67", "68", "69", "70", "71", "72", "73", "74", "75", "76", "77", "78", "79", "80", "81", "82"]
  val_sequences: ["83", "84", "85", "86"]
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
  cond_dropout: 0.15
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 1800
  batch_size: 4
  lr: 0.0002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 300
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

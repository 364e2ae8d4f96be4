# The LMSCNet-style baseline (lmscnet_kitti_mix.yaml) continued on stage 1's pairs of structure_kitti_streets.yaml,
# beside it and for at least its wall clock:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_streets.yaml --init-from models/kitti/lmscnet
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
stage: lmscnet
spec: kitti
seed: 7
device: auto
threads: 1
out: runs/lmscnet_kitti_streets
data:
  root: data/synth_kitti_s1
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43", "44", "45", "46", "47", "48", "49", "50", "51", "52", "53", "54", "55", "56", "57", "58", "59", "60", "61", "62", "63", "64", "65", "66", "67", "68", "69", "70", "71", "72", "73", "74", "75", "76", "77", "78", "79", "80", "81", "82"]
  val_sequences: ["83", "84", "85", "86"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 2600
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

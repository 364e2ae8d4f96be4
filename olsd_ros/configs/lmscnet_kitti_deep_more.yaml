# The shipped LMSCNet-style baseline (lmscnet_kitti_deep.yaml) continued on the same pairs beside our head's
# continuation (refine_kitti_deep_more.yaml), for its wall clock plus the 709 s it was short after the last one:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_deep_more.yaml --init-from models/kitti/lmscnet
# and again from that run's weights (shipped in models/kitti/lmscnet) beside the head's second run:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_deep_more.yaml --init-from models/kitti/lmscnet \
#     --seed 20 --out runs/lmscnet_kitti_deep_more_b
# Data: data/synth_kitti_mix of lmscnet_kitti_mix.yaml (train: residential 00-27 and 30-43; val 28-29, 44-45).
stage: lmscnet
spec: kitti
seed: 18
device: auto
threads: 1
out: runs/lmscnet_kitti_deep_more
data:
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29", "44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 2300
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 575
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

# The shipped LMSCNet-style baseline (lmscnet_kitti_deep_more.yaml, third run) continued for the 8059 s it is
# short of ours after the ninth stop's decoder run and the head on its completions (models/kitti/README.md,
# Compute; about 1.15 s per step), on the pairs that head got (refine_kitti_decoder.yaml):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_decoder.yaml --init-from models/kitti/lmscnet
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_decoder.yaml --resume      # to continue
# Data: data/synth_kitti_mix of refine_kitti_decoder.yaml (train: residential 00-13 and real-like 30-35; val 28-29,
# 44-45).
stage: lmscnet
spec: kitti
seed: 30
device: auto
threads: 1
out: runs/lmscnet_kitti_decoder
data:
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 7000
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 1000
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 8059                # the 8059 s it is short: the run stops there (evaluated, saved, exported)

# The LMSCNet-style baseline continued once more (from models/kitti/next_lmscnet_more, the 3000 steps of
# lmscnet_kitti_wide_more.yaml) so that its wall clock covers the candidate models/kitti/next_fill_keep's: that
# candidate's front end is models/kitti/segment (next_lmscnet then: this network at step 4200 of lmscnet_kitti_wide.yaml) and its
# heads took 3457 s (refine_kitti_fill.yaml) + 917 s (refine_kitti_fill_keep.yaml) + about 1000 s of caches on top,
# against this network's 4208 s of lmscnet_kitti_wide_more.yaml; this run adds 1300 s.
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_wide_more2.yaml --init-from models/kitti/next_lmscnet_more
# Data: data/synth_kitti_mix of refine_kitti_wide.yaml (train: residential 00-13 and real-like 30-35; val 28-29,
# 44-45).
stage: lmscnet
spec: kitti
seed: 35
device: auto
threads: 1
out: runs/lmscnet_kitti_wide_more2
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
  steps: 1600                     # about 1 step/s (the channels-last conv): the wall clock below ends it first
  batch_size: 2
  lr: 0.000014                    # where the cosine of lmscnet_kitti_wide_more.yaml ended
  weight_decay: 0.01
  warmup_steps: 20
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 1300

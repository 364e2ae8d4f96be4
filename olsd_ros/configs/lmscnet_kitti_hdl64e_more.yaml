# The LMSCNet-style baseline (lmscnet_kitti_hdl64e.yaml) continued on the refinement head's pairs of the
# real-like sensor (refine_kitti_hdl64e.yaml), beside the head's training and for at least its wall clock:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_hdl64e_more.yaml --init-from runs/lmscnet_kitti_hdl64e/model
# Data: olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --first 30 --sequences 16 --frames 20 --gt-every 2 \
#         --out data/synth_kitti_hdl64e_more
stage: lmscnet
spec: kitti
seed: 4
device: auto
threads: 1
out: runs/lmscnet_kitti_hdl64e_more
data:
  root: data/synth_kitti_hdl64e_more
  train_sequences: ["30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 800
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 250
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

# The LMSCNet-style baseline continued, towards the training time of our stages (same data):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_long.yaml --init-from models/kitti/lmscnet
# First run: lmscnet_kitti.yaml (one thread: ~0.25 s a forward pass of a whole scene).
# Data: olsd synth --preset kitti --seed 100 --sequences 6 --frames 20 --gt-every 2 --out data/synth_kitti_train
#       (the same split as structure_kitti.yaml; held out: data/synth_kitti_val, seed 900)
stage: lmscnet
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/lmscnet_kitti_long
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label (olsd synth output or SemanticKITTI)
  train_sequences: ["00", "01", "02", "03", "04"]
  val_sequences: ["05"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 1500
  batch_size: 2
  lr: 0.001
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 400
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

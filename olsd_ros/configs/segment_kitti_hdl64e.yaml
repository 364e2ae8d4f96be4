# The shipped front end (segment_kitti.yaml) continued on scans of the real-like sensor (issue 13, item 6):
#   olsd train segment --config olsd_ros/configs/segment_kitti_hdl64e.yaml --init-from models/kitti/segment
# Data: olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_hdl64e_train
# Sequences 00-13 train the stages continued on this sensor (front end, stage 1); 14-27 are kept for the
# refinement head's completions (refine_kitti_hdl64e.yaml); 28-29 validate.
stage: segment
spec: kitti
seed: 3
device: auto
threads: 1
out: runs/segment_kitti_hdl64e
data:
  root: data/synth_kitti_hdl64e_train  # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["28", "29"]
  augment: true
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 900
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 20
  eval_batches: 3

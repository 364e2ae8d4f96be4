# The LMSCNet-style baseline continued on the same enlarged data as structure_kitti_cond_more.yaml (fair: the
# baseline sees every pair our stages see):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_more.yaml --init-from models/kitti/lmscnet
# Data: olsd synth --preset kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_train
stage: lmscnet
spec: kitti
seed: 1
device: auto
threads: 1
out: runs/lmscnet_kitti_more
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label (olsd synth output or SemanticKITTI)
  train_sequences: ["00", "01", "02", "03", "04", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29"]
  val_sequences: ["05"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 2000
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 400
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

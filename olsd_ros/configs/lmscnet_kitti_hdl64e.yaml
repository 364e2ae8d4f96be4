# The LMSCNet-style baseline continued on scans of the real-like sensor (issue 13, item 6), on the pairs our front
# end and stage 1 continued on and more (00-27), for more than their wall clock; then lmscnet_kitti_hdl64e_more.yaml:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_hdl64e.yaml --init-from models/kitti/lmscnet
# Data: olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_hdl64e_train
stage: lmscnet
spec: kitti
seed: 3
device: auto
threads: 1
out: runs/lmscnet_kitti_hdl64e
data:
  root: data/synth_kitti_hdl64e_train
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 3400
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

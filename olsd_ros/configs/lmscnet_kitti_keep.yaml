# The LMSCNet-style baseline continued once more on the refinement head's scans, for about the wall clock of the
# head's keep-term continuation (refine_kitti_keep.yaml): the baseline gets every pair and every second our head
# gets on them (3533 s + this run against the head's 2535 s + its continuation).
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_keep.yaml --init-from models/kitti/lmscnet
# Data: olsd synth --preset kitti --seed 100 --first 30 --sequences 30 --frames 20 --gt-every 2 --out data/synth_kitti_more
stage: lmscnet
spec: kitti
seed: 2
device: auto
threads: 1
out: runs/lmscnet_kitti_keep
data:
  root: data/synth_kitti_more     # sequences 30-59 of seed 100: the scans the refinement head trains on
  train_sequences: ["30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43", "44", "45", "46", "47", "48", "49", "50", "51", "52", "53", "54", "55", "56", "57"]
  val_sequences: ["58", "59"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 700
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

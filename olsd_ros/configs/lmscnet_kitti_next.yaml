# The LMSCNet-style baseline continued beside refine_kitti_next.yaml (the head of the candidates' pipeline), on
# the same thin-truth pairs, for at least that run's wall clock with its cache; from the baseline already continued
# on them (lmscnet_kitti_thin.yaml):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_next.yaml --init-from models/kitti/next_lmscnet_thin
# Data: data/synth_kitti_thin of refine_kitti_thin.yaml.
stage: lmscnet
spec: kitti
seed: 44
device: auto
threads: 1
out: runs/lmscnet_kitti_next
data:
  root: data/synth_kitti_thin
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
  steps: 2000                     # about 1 step/s: the wall clock below ends it first
  batch_size: 2
  lr: 0.0001                      # a fresh cosine for the new targets, as the head's
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 1500                # the head's 1500 steps and its cache (refine_kitti_next.yaml)

# The LMSCNet-style baseline's owed time (nineteenth stop): ours' shipped stages hold about 20,300 s of training the
# baseline never matched (stage 1's generation runs, 14,973 s, and the wider patch decoder, 6003 s: models/kitti
# card, Compute). Continued on the thin-truth pairs (the data on disk; stage 1's 136 generation streets are pairs of
# the same kind) in parts that fit a session, each from the last part's export, until that time is given:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_owed.yaml --init-from models/kitti/lmscnet   # part 1
#   (part N >= 2: --init-from models/candidates/lmscnet_kitti_owed --seed 44 + N)
# then runs/lmscnet_kitti_owed/model and metrics.jsonl (as metrics_partN.jsonl) go to models/candidates/lmscnet_kitti_owed.
# Data: data/synth_kitti_thin of refine_kitti_thin.yaml.
stage: lmscnet
spec: kitti
seed: 45
device: auto
threads: 1
out: runs/lmscnet_kitti_owed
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
  steps: 8000                     # about 1.4 steps/s alone on a core: the wall clock below ends it first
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
  max_wall_s: 4200                # one session's part

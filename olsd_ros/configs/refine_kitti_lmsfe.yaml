# The shipped head continued on the completions of the pipeline whose front end is the LMSCNet-style baseline's
# network itself (models/kitti/next_lmsfe: segment/ names ../segment, next_lmscnet then, read at the scan's hits; the other stages
# shipped). Trained to complete rather than to label hits, that network labels the real sample's poles far better
# (geometry only, no head: pole 1.3 -> 10.4 IoU, mIoU 8.4 -> 9.2, K = 9):
#   olsd train refine --config olsd_ros/configs/refine_kitti_lmsfe.yaml --init-from models/kitti/refine
#   olsd refine eval --head runs/refine_kitti_lmsfe/model --cache runs/refine_cache_kitti_lmsfe \
#     --sequences 28 29 44 45 --thresholds 0.4 0.45 0.5
# Data: the pairs of refine_kitti_wide.yaml.
stage: refine
spec: kitti
seed: 33
device: auto
threads: 1
out: runs/refine_kitti_lmsfe
data:
  model: models/kitti/next_lmsfe   # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_lmsfe
  val_cache: runs/refine_cache_kitti_lmsfe
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  embed: 4                        # features per (class, tri-state) of a voxel
  squeeze: 32                     # BEV channels after the 1x1 conv over height x embed
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV: 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel
  reach: 2                        # classify voxels within 2 voxels (x, y; 1 in z) of the completion's surfaces
  prior: 4.0                      # initial logit of the input class (an untrained head keeps the completion)
  threshold: 0.5                  # occupied where the non-empty classes hold more than this probability
train:
  steps: 3000
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

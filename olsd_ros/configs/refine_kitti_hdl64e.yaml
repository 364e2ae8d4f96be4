# The shipped kitti refinement head (refine_kitti_keep.yaml) continued on the completions of scans of the real-like
# sensor (issue 13, item 6), made by the pipeline whose front end was continued on that sensor first
# (segment_kitti_hdl64e.yaml, installed in models/kitti/segment; stage 1's continuation was not kept: model card).
# The pipeline refuses a head trained on other upstream weights, so the shipped head is moved aside first:
#   mv models/kitti/refine runs/refine_kitti_keep_shipped
#   olsd train refine --config olsd_ros/configs/refine_kitti_hdl64e.yaml --init-from runs/refine_kitti_keep_shipped
# Data: olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --first 30 --sequences 16 --frames 20 --gt-every 2 \
#         --out data/synth_kitti_hdl64e_more
#       (train: 30-43, streets no stage has seen, as in refine_kitti.yaml; val: 44-45). Streets 00-29 of seed 100
#       are the ones stages 1 and 2 were fitted to: a head trained on their completions learns from completions
#       better than those of new streets and over-fills new ones (model card).
stage: refine
spec: kitti
seed: 3
device: auto
threads: 1
out: runs/refine_kitti_hdl64e_more
data:
  model: models/kitti             # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_hdl64e_more
  train_sequences: ["30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["44", "45"]
  cache: runs/refine_cache_kitti_hdl64e_more
  val_cache: runs/refine_cache_kitti_hdl64e_more
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  embed: 4                        # features per (class, tri-state) of a voxel
  squeeze: 32                     # BEV channels after the 1x1 conv over height x embed
  channels: [16, 32, 48]          # 2D U-Net over the BEV: 256, 128, 64
  groups: 8
  head_channels: 4                # features per voxel
  reach: 2                        # classify voxels within 2 voxels (x, y; 1 in z) of the completion's surfaces
  prior: 4.0                      # initial logit of the input class (an untrained head keeps the completion)
  threshold: 0.5                  # occupied where the non-empty classes hold more than this probability
train:
  steps: 2000
  batch_size: 2
  lr: 0.001
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

# The shipped kitti refinement head, continued from the first run (refine_kitti.yaml) with the keep term:
#   olsd train refine --config olsd_ros/configs/refine_kitti_keep.yaml --init-from models/kitti/refine
# keep_weight: cross-entropy toward the completion's own class at the candidate voxels whose target is not scored
# (no scan of the sequence saw them: above the scored heights, inside solids); without it the head filled that
# space with invented `trunk` (45% of its occupied voxels on the selection frames; 8% with it). Data and caches as
# refine_kitti.yaml.
stage: refine
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/refine_kitti_keep
data:
  model: models/kitti             # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_more
  train_sequences: ["30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43", "44", "45", "46", "47", "48", "49", "50", "51", "52", "53", "54", "55", "56", "57"]
  val_sequences: ["58", "59"]
  cache: runs/refine_cache_kitti_more
  val_cache: runs/refine_cache_kitti_more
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
  steps: 3000
  batch_size: 2
  lr: 0.002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

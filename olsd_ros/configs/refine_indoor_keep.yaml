# The shipped indoor refinement head, continued from the first run (refine_indoor.yaml) with the keep term:
#   olsd train refine --config olsd_ros/configs/refine_indoor_keep.yaml --init-from models/indoor/refine
# keep_weight: cross-entropy toward the completion's own class at the candidate voxels whose target is not scored
# (no scan of the sequence saw them); without it the head filled that space with invented furniture (28% of its
# occupied voxels on the validation frames; 3% with it). Data and caches as refine_indoor.yaml.
stage: refine
spec: indoor
seed: 0
device: auto
threads: 1
out: runs/refine_indoor_keep
data:
  model: models/indoor            # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_indoor_more
  train_sequences: ["12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
  cache: runs/refine_cache_indoor_more
  val_cache: runs/refine_cache_indoor_more
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
model:
  embed: 4                        # features per (class, tri-state) of a voxel
  squeeze: 32                     # BEV channels after the 1x1 conv over height x embed
  channels: [16, 32, 48]          # 2D U-Net over the BEV: 128, 64, 32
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

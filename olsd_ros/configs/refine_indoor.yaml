# Observation-aware refinement head (issue 11 item 6) of the shipped indoor pipeline, sized for a 2-core CPU:
#   olsd train refine --config olsd_ros/configs/refine_indoor.yaml
# Trained on the pipeline's own completions of scans no other stage has seen (sequences 12-29 of seed 100):
#   olsd synth --preset indoor --seed 100 --first 12 --sequences 18 --frames 20 --gt-every 2 --out data/synth_indoor_more
# The caches are built first (the pipeline of data.model at its default setting, geometry only, ~1 s per frame).
stage: refine
spec: indoor
seed: 0
device: auto
threads: 1
out: runs/refine_indoor
data:
  model: models/indoor            # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_indoor_more
  train_sequences: ["12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
  cache: runs/refine_cache_indoor_more
  val_cache: runs/refine_cache_indoor_more
  augment: true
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

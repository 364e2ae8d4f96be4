# A seconds-long refinement-head run for tests and smoke checks (data.model, root and the caches are set by the
# caller).
stage: refine
spec: kitti
seed: 0
device: cpu
threads: 1
out: runs/refine_tiny
data:
  model: models/kitti
  root: data/synth_tiny
  train_sequences: ["00"]
  val_sequences: ["01"]
  cache: runs/refine_tiny_cache
  val_cache: runs/refine_tiny_cache
  crop: [64, 64]
model:
  embed: 2
  squeeze: 4
  channels: [4, 8]
  groups: 4
  head_channels: 2
train:
  steps: 4
  batch_size: 1
  lr: 0.005
  warmup_steps: 1
  ema_decay: 0.5
  num_workers: 0
  eval_every: 2
  ckpt_every: 4
  log_every: 2
  eval_batches: 1

# A seconds-long segmenter run for tests and smoke checks (data.root is set by the caller).
stage: segment
spec: kitti
seed: 0
device: cpu
threads: 1
out: runs/segment_tiny
data:
  root: data/synth_tiny
  train_sequences: ["00"]
  val_sequences: ["01"]
  crop: [64, 64]                  # training crops: a 64x64 step is ~10x cheaper than a whole scene
model:
  channels: [4, 8]
  groups: 4
  head_channels: 2
  head_dilations: [1]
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

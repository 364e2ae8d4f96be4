# A seconds-long scan-conditioned structure-diffusion run for tests (data.root is set by the caller).
stage: structure
spec: kitti
seed: 0
device: cpu
out: runs/structure_tiny_cond
data:
  root: data/synth_tiny
  train_sequences: ["00"]
  val_sequences: ["01"]
model:
  channels: [4, 8]
  groups: 4
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  condition: [hit, free, unknown, points, fill, fill_low, column_min, column_max, height]
  cond_dropout: 0.2
  eval: {timesteps: [100, 500], samples: 1, steps: 3}
train:
  steps: 6
  batch_size: 2
  lr: 0.002
  warmup_steps: 2
  ema_decay: 0.5
  num_workers: 0
  eval_every: 3
  ckpt_every: 6
  log_every: 3
  eval_batches: 1

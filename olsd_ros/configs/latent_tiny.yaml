# A seconds-long latent-diffusion run for tests and smoke checks (the caller sets data.vae / root / cache).
stage: latent
spec: kitti
seed: 0
device: cpu
out: runs/latent_tiny
data:
  cache: runs/latent_cache_tiny
  train_sequences: ["00"]
  val_sequences: ["01"]
model:
  channels: [8, 16]
  groups: 4
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: epsilon
  eval: {timesteps: [100, 500], samples: 1, steps: 3}
train:
  steps: 8
  batch_size: 2
  lr: 0.002
  warmup_steps: 2
  ema_decay: 0.5
  num_workers: 0
  eval_every: 4
  ckpt_every: 8
  log_every: 4
  eval_batches: 1

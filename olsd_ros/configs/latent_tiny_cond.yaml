# A seconds-long scan-conditioned latent-diffusion run for tests (the caller sets data: vae, root, cache, segment,
# condition, val_condition).
stage: latent
spec: kitti
seed: 0
device: cpu
out: runs/latent_tiny_cond
data:
  cache: runs/latent_cache_tiny
  train_sequences: ["00"]
  val_sequences: ["01"]
model:
  channels: [8, 16]
  groups: 4
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  cond_dropout: 0.2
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

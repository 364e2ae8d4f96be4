# A tiny VAE for tests and smoke runs: a few seconds per dozen steps on a 2-core CPU.
stage: vae
spec: kitti
seed: 0
device: cpu
out: runs/vae_tiny
data:
  root: data/toy
  train_sequences: ["00"]
  val_sequences: ["01"]
model:
  depth_stop: 5
  channels: [8, 16]
  latent_dim: 4
  resblocks: 1
  groups: 4
  patch_embed: 8
  patch_hidden: 8
train:
  steps: 40
  batch_size: 2
  lr: 0.01
  warmup_steps: 2
  ema_decay: 0.8
  num_workers: 0
  eval_every: 40
  ckpt_every: 40
  log_every: 5
  eval_batches: 1

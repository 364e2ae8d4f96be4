# Patch/graph VAE for the indoor preset, sized for a 2-core CPU.
# Data: olsd synth --preset indoor --seed 100 --sequences 12 --frames 20 --gt-every 2 --out data/synth_indoor_train
#       olsd synth --preset indoor --seed 900 --sequences 3 --frames 20 --gt-every 5 --out data/synth_indoor_val
stage: vae
spec: indoor
seed: 0
device: auto
threads: 1                 # two runs share the 2 cores of the training machine
out: runs/vae_indoor
data:
  root: data/synth_indoor_train
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11"]
  val_root: data/synth_indoor_val
  val_sequences: ["00", "01", "02"]
  crop: [64, 64]            # aligned quarter-scene crops for training; evaluation uses whole scenes
model:
  depth_stop: 5
  channels: [32, 64]
  latent_dim: 16
  resblocks: 1
  groups: 8
  patch_embed: 16
  patch_hidden: 16
  loss: {beta: 0.001, split_weight: 1.0, class_weight_power: 0.5}
train:
  steps: 800
  batch_size: 2
  lr: 0.002
  warmup_steps: 100
  ema_decay: 0.99
  num_workers: 1
  eval_every: 200
  ckpt_every: 100
  eval_batches: 6

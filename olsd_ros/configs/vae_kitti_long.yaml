# Patch/graph VAE for the kitti preset, continued from the shipped 800-step model with milder class weights
# (the shipped one over-predicts occupied voxels: held-out precision 0.68, recall 0.92).
#   olsd train vae --config olsd_ros/configs/vae_kitti_long.yaml --init-from models/kitti/vae
# Data: as vae_kitti.yaml.
stage: vae
spec: kitti
seed: 1
device: auto
threads: 1                 # two runs share the 2 cores of the training machine
out: runs/vae_kitti_long
data:
  root: data/synth_kitti_train
  train_sequences: ["00", "01", "02", "03", "04", "05"]
  val_root: data/synth_kitti_val
  val_sequences: ["00", "01", "02"]
  crop: [128, 128]
model:
  depth_stop: 5
  channels: [32, 64]
  latent_dim: 16
  resblocks: 1
  groups: 8
  patch_embed: 16
  patch_hidden: 16
  loss: {beta: 0.001, split_weight: 1.0, class_weight_power: 0.2}
train:
  steps: 2000
  batch_size: 2
  lr: 0.001
  warmup_steps: 50
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 10
  eval_batches: 3

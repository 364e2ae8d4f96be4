# The kitti VAE's decoder continued on all 30 training streets with the shipped encoder copied and frozen
# (model.encoder_from): every grid keeps its latents, so stage 2 stays valid; the refinement head reads the
# decoder's output and is continued on its completions before the VAE ships.
#   olsd train vae --config olsd_ros/configs/vae_kitti_decoder.yaml --init-from models/kitti/vae
# Data: data/synth_kitti_train (models/kitti/README.md; the shipped VAE had sequences 00-05 of it).
stage: vae
spec: kitti
seed: 24
device: auto
threads: 1                 # two runs share the 2 cores of the training machine
out: runs/vae_kitti_decoder
data:
  root: data/synth_kitti_train
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14",
                    "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29"]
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
  encoder_from: models/kitti/vae
  loss: {beta: 0.001, split_weight: 1.0, class_weight_power: 0.2}
train:
  steps: 4000
  batch_size: 2
  lr: 0.0005
  warmup_steps: 50
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 10
  eval_batches: 3

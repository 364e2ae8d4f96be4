# Stage 2 (kitti's scan-conditioned latent model) continued on the 32-ring yards' (scan, ground-truth latent)
# pairs, the scan condition carved with the grazing margin the ring32 pipeline uses (models/ring32/README.md: with
# the true coarse structure the yards score 49.3 IoU at recall 49.8, so stage 2 is the limit). Started at the end
# of the eighth stop; continue with --resume:
#   olsd train latent --config olsd_ros/configs/latent_yard_ring32.yaml --init-from models/kitti/latent
# Data: data/synth_kitti_yard_train of models/ring32/README.md (00-27 train, 28-29 validation).
stage: latent
spec: kitti
seed: 27
device: auto
threads: 1
out: runs/latent_yard_ring32
data:
  vae: models/kitti/vae
  root: data/synth_kitti_yard_train
  cache: runs/latent_cache_yard_train
  segment: models/kitti/segment
  condition: runs/latent_cond_yard_grazing
  val_condition: runs/latent_cond_yard_grazing
  carving_margin: grazing
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
model:
  channels: [48, 96]
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  cross_depth: true
  num_train_timesteps: 1000
  beta_schedule: linear
  beta_start: 0.0001
  beta_end: 0.02
  prediction_type: sample
  spacing: trailing
  clip: 4.0
  cond_dropout: 0.1
  eval: {timesteps: [50, 250, 500, 750, 999], samples: 1, steps: 3}
train:
  steps: 4000
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 50
  eval_batches: 6

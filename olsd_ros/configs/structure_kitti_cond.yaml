# Scan-conditioned structure diffusion (stage 1), kitti preset, sized for a 2-core CPU: the U-Net takes the
# scan's coarse evidence (structure.condition.FEATURES) as input channels, trained on (scan, ground truth) pairs
# of the ground-truth frames, the condition dropped for 15% of the samples (unconditional generation and
# classifier-free guidance from the same weights). x0 prediction: its one-step estimate is itself a completion.
#   olsd train structure --config olsd_ros/configs/structure_kitti_cond.yaml
# Data: olsd synth --preset kitti --seed 100 --sequences 6 --frames 20 --gt-every 2 --out data/synth_kitti_train
#       (the split of lmscnet_kitti.yaml: train 00-04, val 05)
stage: structure
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/structure_kitti_cond
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04"]
  val_sequences: ["05"]
  augment: true
model:
  channels: [16, 32, 64]
  blocks_per_level: 1
  groups: 8
  dropout: 0.0
  num_train_timesteps: 1000
  beta_schedule: cosine
  prediction_type: sample
  spacing: trailing
  clip: 1.0
  condition: [hit, free, unknown, points, fill, fill_low, column_min, column_max, height]
  cond_dropout: 0.15
  eval: {timesteps: [50, 250, 500, 750], samples: 2, steps: 5}
train:
  steps: 3500
  batch_size: 4
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 100
  grad_clip: 1.0
  ema_decay: 0.995
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 25
  eval_batches: 3

# LMSCNet-style regression baseline, indoor preset (128x128x32 at 0.05 m), sized for a 2-core CPU:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_indoor.yaml
# Data: olsd synth --preset indoor --seed 100 --sequences 12 --frames 20 --gt-every 2 --out data/synth_indoor_train
#       (the same split as structure_indoor.yaml; held out: data/synth_indoor_val, seed 900)
stage: lmscnet
spec: indoor
seed: 0
device: auto
threads: 1
out: runs/lmscnet_indoor
data:
  root: data/synth_indoor_train   # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10"]
  val_sequences: ["11"]
  augment: true
model:
  channels: [32, 48, 64, 80]      # the grid has a quarter of the kitti voxels: LMSCNet's own widths fit
  groups: 8
  head_channels: 4
  head_dilations: [1, 2]
train:
  steps: 600
  batch_size: 2
  lr: 0.002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 200
  ckpt_every: 100
  log_every: 20
  eval_batches: 5

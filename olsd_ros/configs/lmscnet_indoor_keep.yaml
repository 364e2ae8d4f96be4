# The indoor LMSCNet-style baseline continued once more on the refinement head's scans, for about the wall clock
# of the head's keep-term continuation (refine_indoor_keep.yaml, 1586 s): the baseline gets every pair and every
# second our head gets on them (1580 + this run against 1728 + 1586 s).
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_indoor_keep.yaml --init-from models/indoor/lmscnet
# Data: olsd synth --preset indoor --seed 100 --first 12 --sequences 18 --frames 20 --gt-every 2 --out data/synth_indoor_more
stage: lmscnet
spec: indoor
seed: 2
device: auto
threads: 1
out: runs/lmscnet_indoor_keep
data:
  root: data/synth_indoor_more    # sequences 12-29 of seed 100: the scans the refinement head trains on
  train_sequences: ["12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27"]
  val_sequences: ["28", "29"]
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

# The 32-ring yard baseline (models/ring32/lmscnet, lmscnet_yard_ring32_more_b.yaml) continued for the wall clock of
# our sixteenth-stop yard run (refine_yard_ring32_fill.yaml: its cache and its head, 2369 s), on the same data:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_yard_ring32_more_c.yaml --init-from models/ring32/lmscnet
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_yard_ring32_more_c.yaml --resume      # to continue
# Data: data/synth_kitti_yard_all of lmscnet_yard_ring32.yaml.
stage: lmscnet
spec: kitti
seed: 42
device: auto
threads: 1
out: runs/lmscnet_yard_ring32_more_c
data:
  root: data/synth_kitti_yard_all
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 2400
  batch_size: 2
  lr: 0.00025
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 290
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 2369                # our run's wall clock: its cache and its 3000 steps, 2369 s (2122 s of steps)

# The shipped LMSCNet-style baseline continued for the time ours adds with the wider patch decoder
# (vae_kitti_wide_decoder.yaml: 8823 s clocked, of which 2820 s paused for a bench, so 6003 s), the head on its
# completions (refine_kitti_wide.yaml, 1864 s with its cache), the front end continued on the mix
# (segment_kitti_mix.yaml, 3094 s) and the head on that pipeline's completions (refine_kitti_fe.yaml, 2587 s with its
# cache): 13,548 s, on their pairs (the run was started with 7500 s and 5500 steps, raised at step 400):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_wide.yaml --init-from models/kitti/lmscnet
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_wide.yaml --resume      # to continue
# Data: data/synth_kitti_mix of refine_kitti_wide.yaml (train: residential 00-13 and real-like 30-35; val 28-29,
# 44-45).
stage: lmscnet
spec: kitti
seed: 31
device: auto
threads: 1
out: runs/lmscnet_kitti_wide
data:
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 7500
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 1000
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 13548               # what ours adds: the wider decoder, the front end and two heads (header)

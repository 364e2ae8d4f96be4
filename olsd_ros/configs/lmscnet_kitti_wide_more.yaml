# The LMSCNet-style baseline continued (from models/kitti/segment since the fourteenth stop (next_lmscnet then), step 4200 of lmscnet_kitti_wide.yaml) for
# at least the time the candidate models/kitti/next_lmsfe adds on top of that network, which it uses as its front
# end: the head of refine_kitti_lmsfe.yaml, trained beside this run on the same pairs:
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_wide_more.yaml --init-from models/kitti/segment   # next_lmscnet then
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_wide_more.yaml --resume      # to continue
# Data: data/synth_kitti_mix of refine_kitti_wide.yaml (train: residential 00-13 and real-like 30-35; val 28-29,
# 44-45).
stage: lmscnet
spec: kitti
seed: 34
device: auto
threads: 1
out: runs/lmscnet_kitti_wide_more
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
  steps: 3000                     # 2600 until its stop at 3000 s (step 2148); raised with max_wall_s for the resume
  batch_size: 2
  lr: 0.00014                     # where the cosine of lmscnet_kitti_wide.yaml stood at its step 4200
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10
  max_wall_s: 4300                # at least the heads of refine_kitti_lmsfe.yaml and refine_kitti_fill.yaml (caches
                                  # included); 3000 s (the first head) until step 2148, then `--resume`

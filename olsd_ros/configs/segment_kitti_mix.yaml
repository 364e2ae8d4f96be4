# The shipped front end (segment_kitti.yaml, then segment_kitti_hdl64e.yaml) continued on the pairs of the residential
# and real-like streets that stage 2, the head and the baseline train on (refine_kitti_wide.yaml). On their 40
# validation frames the shipped front end labels hits at 0.755 accuracy, pole 0.147 IoU (`olsd segment eval`):
#   olsd train segment --config olsd_ros/configs/segment_kitti_mix.yaml --init-from models/kitti/segment
#   olsd segment eval --model runs/segment_kitti_mix/model --data data/synth_kitti_mix --sequences 28 29 44 45
stage: segment
spec: kitti
seed: 32
device: auto
threads: 1
out: runs/segment_kitti_mix
data:
  root: data/synth_kitti_mix       # sequences/NN/velodyne/*.bin + voxels/*.label
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 2000
  batch_size: 2
  lr: 0.0003
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

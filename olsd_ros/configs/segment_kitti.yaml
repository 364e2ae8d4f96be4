# Hit-voxel segmenter (semantic pseudo-labels of a geometry-only scan for the pipeline's label path), kitti preset,
# sized for a 2-core CPU. The LMSCNet baseline's network; CE only at the scan's hit voxels.
#   olsd train segment --config olsd_ros/configs/segment_kitti.yaml
# Data: the same split as lmscnet_kitti.yaml (olsd synth --preset kitti --seed 100 ... --out data/synth_kitti_train)
stage: segment
spec: kitti
seed: 0
device: auto
threads: 1
out: runs/segment_kitti
data:
  root: data/synth_kitti_train    # sequences/NN/velodyne/*.bin + voxels/*.label (olsd synth output or SemanticKITTI)
  train_sequences: ["00", "01", "02", "03", "04"]
  val_sequences: ["05"]
  augment: true
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 1500
  batch_size: 2
  lr: 0.002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 250
  ckpt_every: 100
  log_every: 20
  eval_batches: 3

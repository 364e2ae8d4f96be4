# The 32-ring yard head on the grazing carving (refine_yard_ring32_grazing.yaml, shipped in models/ring32/refine)
# continued on the completions of the pipeline whose stage 1 went on on the grazing margin's features
# (structure_yard_ring32_grazing.yaml):
#   mkdir -p runs/ring32_grazing_s1 && cp models/ring32/stages.yaml models/ring32/defaults.yaml runs/ring32_grazing_s1/
#   sed -i 's|\.\./kitti|../../models/kitti|' runs/ring32_grazing_s1/stages.yaml
#   cp -r runs/structure_yard_ring32_grazing/model runs/ring32_grazing_s1/structure
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32_grazing_s1.yaml --init-from models/ring32/refine
# Data: data/synth_kitti_yard_head of refine_yard_ring32.yaml.
stage: refine
spec: kitti
seed: 26
device: auto
threads: 1
out: runs/refine_yard_ring32_grazing_s1
data:
  model: runs/ring32_grazing_s1   # the yard pipeline with stage 1 on the grazing features (sha256s and margin kept)
  root: data/synth_kitti_yard_head
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["14", "15"]
  cache: runs/refine_cache_yard_ring32_grazing_s1
  val_cache: runs/refine_cache_yard_ring32_grazing_s1
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  embed: 4                        # features per (class, tri-state) of a voxel
  squeeze: 32                     # BEV channels after the 1x1 conv over height x embed
  channels: [16, 32, 48]          # 2D U-Net over the BEV: 256, 128, 64
  groups: 8
  head_channels: 4                # features per voxel
  reach: 2                        # classify voxels within 2 voxels (x, y; 1 in z) of the completion's surfaces
  prior: 4.0                      # initial logit of the input class (an untrained head keeps the completion)
  threshold: 0.5                  # occupied where the non-empty classes hold more than this probability
train:
  steps: 3000
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

# The refinement head for the 32-ring sensor on yards (issue 13, item 6): the shipped kitti head continued on the
# completions of the yard pipeline (models/kitti with the yard stage 1 of structure_yard_ring32.yaml, committed as
# models/ring32/structure), on yards no stage saw:
#   mkdir -p runs/ring32 && cp -r models/kitti/vae models/kitti/latent models/kitti/segment \
#     models/kitti/defaults.yaml runs/ring32/ && cp -r models/ring32/structure runs/ring32/structure
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32.yaml --init-from models/kitti/refine
# Data: olsd synth --preset kitti --sensor ring32_measured --yard 1.0 --seed 600 --sequences 16 --frames 20 \
#         --gt-every 2 --out data/synth_kitti_yard_head        (train 00-13, val 14-15)
stage: refine
spec: kitti
seed: 13
device: auto
threads: 1
out: runs/refine_yard_ring32
data:
  model: runs/ring32              # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_yard_head
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["14", "15"]
  cache: runs/refine_cache_yard_ring32
  val_cache: runs/refine_cache_yard_ring32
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

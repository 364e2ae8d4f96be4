# Not shipped (models/kitti/README.md: it lost 0.7 mIoU on validation). The shipped kitti refinement head
# (refine_kitti_mix.yaml) continued on the completions of the stage 1 continued on
# 53 streets (structure_kitti_streets.yaml), on the head's streets that stage 1 did not see:
#   mkdir -p runs/kitti_streets && cp -r models/kitti/* runs/kitti_streets/ && rm -r runs/kitti_streets/structure && \
#     cp -r runs/structure_kitti_streets/model runs/kitti_streets/structure     # (the trainer's export)
#   olsd train refine --config olsd_ros/configs/refine_kitti_streets.yaml --init-from models/kitti/refine
# Data: data/synth_kitti_mix of refine_kitti_mix.yaml (train: residential 15-27 and real-like 38-43; val: 28-29 and
# 44-45, as before; residential 00-14 and real-like 30-37 went to stage 1).
stage: refine
spec: kitti
seed: 7
device: auto
threads: 1
out: runs/refine_kitti_streets
data:
  model: runs/kitti_streets       # the pipeline whose completions the head refines: models/kitti with the stage 1
                                  # of structure_kitti_streets.yaml (its stages' sha256 are kept)
  root: data/synth_kitti_mix
  train_sequences: ["15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_streets
  val_cache: runs/refine_cache_kitti_streets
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
  steps: 2500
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

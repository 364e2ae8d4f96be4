# The shipped four-level refinement head (refine_kitti_deep_warm.yaml, 4000 steps; its curve still rising)
# continued on the same streets at half its learning rate, a fresh warmup + cosine schedule:
#   olsd train refine --config olsd_ros/configs/refine_kitti_deep_more.yaml --init-from models/kitti/refine
# and again from that run's weights (shipped in models/kitti/refine), on other crops:
#   olsd train refine --config olsd_ros/configs/refine_kitti_deep_more.yaml --init-from models/kitti/refine \
#     --seed 19 --out runs/refine_kitti_deep_more_b
#   olsd refine eval --head runs/refine_kitti_deep_more/model --cache runs/refine_cache_kitti_evidence \
#     --sequences 28 29 44 45 --thresholds 0.4 0.45 0.5
stage: refine
spec: kitti
seed: 17
device: auto
threads: 1
out: runs/refine_kitti_deep_more
data:
  model: models/kitti             # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_evidence
  val_cache: runs/refine_cache_kitti_evidence
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  embed: 4                        # features per (class, tri-state) of a voxel
  squeeze: 32                     # BEV channels after the 1x1 conv over height x embed
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV: 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel
  reach: 2                        # classify voxels within 2 voxels (x, y; 1 in z) of the completion's surfaces
  prior: 4.0                      # initial logit of the input class (an untrained head keeps the completion)
  threshold: 0.5                  # occupied where the non-empty classes hold more than this probability
train:
  steps: 4000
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

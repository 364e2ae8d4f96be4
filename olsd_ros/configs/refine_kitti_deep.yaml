# A deeper refinement head for kitti (issue 11): the shipped head's U-Net has three levels (256, 128, 64: a
# receptive field about 9 m across), the baseline's four (about 18 m); the baseline leads on the ground classes
# whose names depend on their surroundings (parking, sidewalk, terrain, vegetation). The fourth level (32 x 32,
# 64 channels) costs little time.
# Trained from scratch on the shipped head's last pairs (refine_kitti_mix.yaml's streets, the evidence cache):
#   olsd train refine --config olsd_ros/configs/refine_kitti_deep.yaml
#   olsd refine eval --head runs/refine_kitti_deep/model --cache runs/refine_cache_kitti_evidence \
#     --sequences 28 29 44 45 --thresholds 0.4 0.45 0.5 --mirror
stage: refine
spec: kitti
seed: 14
device: auto
threads: 1
out: runs/refine_kitti_deep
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
  steps: 6000
  batch_size: 2
  lr: 0.002
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

# The shipped kitti refinement head continued on the same completions with thin-solid ground truth
# (`olsd synth --thin-truth overlap`: poles, fences and signs paint the voxels they pass through, 2.25 voxels per
# pole layer against 5.6 widened; the real sample's accumulated truth has 2.7). The widened truth taught the head
# fat poles that the real sample does not score (kitti card, Limits). The scans are bit-identical to the mix's;
# only the targets differ. From the shipped head, 1500 steps:
#   olsd train refine --config olsd_ros/configs/refine_kitti_thin.yaml --init-from models/kitti/refine
#   olsd refine eval --head runs/refine_kitti_thin/model --cache runs/refine_cache_kitti_thin \
#     --sequences 28 29 44 45 --thresholds 0.4 0.45 0.5 0.55
# Data: the mix of refine_kitti_decoder.yaml (train: residential 00-13, real-like 30-35; val 28-29, 44-45) with
# thin truth, in one root:
#   S="olsd synth --preset kitti --sensor hdl64e_kitti --frames 20 --gt-every 2 --thin-truth overlap --out data/synth_kitti_thin"
#   $S --residential 0.5 --seed 300 --sequences 14; $S --residential 0.5 --seed 300 --first 28 --sequences 2
#   $S --seed 100 --first 30 --sequences 6; $S --seed 100 --first 44 --sequences 2
stage: refine
spec: kitti
seed: 40
device: auto
threads: 1
out: runs/refine_kitti_thin
data:
  model: models/kitti              # the shipped pipeline: the head refines its completions (stages' sha256 kept)
  root: data/synth_kitti_thin
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_thin
  val_cache: runs/refine_cache_kitti_thin
  augment: true
  keep_weight: 0.05               # CE toward the completion at unscored candidates (no invented geometry there)
  crop: [128, 128]                # random crops for training; evaluation: whole scenes
model:
  embed: 4
  squeeze: 32
  channels: [16, 32, 48, 64]
  groups: 8
  head_channels: 4
  reach: 2
  prior: 4.0
  threshold: 0.5
train:
  steps: 1500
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

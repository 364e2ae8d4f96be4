# The shipped kitti refinement head (refine_kitti_hdl64e.yaml) continued on the completions of KITTI-like
# residential streets, mixed with the real-like sensor's streets it was trained on (same upstream stages):
#   olsd train refine --config olsd_ros/configs/refine_kitti_mix.yaml --init-from models/kitti/refine
# Data: the KITTI-like residential streets (issue 13, item 6), streets no stage has seen, and the real-like
# sensor's streets of refine_kitti_hdl64e.yaml, in one folder of links (sequence names do not collide):
#   olsd synth --preset kitti --sensor hdl64e_kitti --residential 0.5 --seed 300 --sequences 30 --frames 20 --gt-every 2 \
#     --out data/synth_kitti_res_train
#   olsd synth --preset kitti --sensor hdl64e_kitti --seed 100 --first 30 --sequences 16 --frames 20 --gt-every 2 \
#     --out data/synth_kitti_hdl64e_more
#   mkdir -p data/synth_kitti_mix/sequences && cd data/synth_kitti_mix/sequences && \
#     for i in $(seq -w 0 29); do ln -s ../../synth_kitti_res_train/sequences/$i $i; done && \
#     for i in $(seq 30 45); do ln -s ../../synth_kitti_hdl64e_more/sequences/$i $i; done
#   (train: residential 00-27 and 30-43; val: residential 28-29 and 44-45)
stage: refine
spec: kitti
seed: 5
device: auto
threads: 1
out: runs/refine_kitti_mix
data:
  model: models/kitti             # the pipeline whose completions the head refines (its stages' sha256 are kept)
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_mix
  val_cache: runs/refine_cache_kitti_mix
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
  steps: 6000
  batch_size: 2
  lr: 0.001
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

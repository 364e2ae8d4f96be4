# Not shipped (models/kitti/README.md: 66.1 / 22.3 on validation against the shipped pair's 66.2 / 22.4).
# The shipped kitti refinement head (refine_kitti_mix.yaml) continued on the completions of the stage 1 continued on
# 53 streets (structure_kitti_streets.yaml), on 39 streets that stage 1 did not see (refine_kitti_streets.yaml had
# 19 of them and lost mIoU):
#   mkdir -p runs/kitti_streets && cp -r models/kitti/* runs/kitti_streets/ && \
#     rm -r runs/kitti_streets/structure runs/kitti_streets/refine && \
#     cp -r runs/structure_kitti_streets/model runs/kitti_streets/structure     # (the trainer's export)
#   olsd train refine --config olsd_ros/configs/refine_kitti_streets_more.yaml --init-from models/kitti/refine
# Data: links (the commands of the datasets are in refine_kitti_mix.yaml and models/kitti/README.md):
#   mkdir -p data/synth_kitti_head2/sequences && cd data/synth_kitti_head2/sequences && \
#     for i in $(seq 15 29); do ln -s ../../synth_kitti_res_train/sequences/$i $i; done && \
#     for i in $(seq 38 45); do ln -s ../../synth_kitti_hdl64e_more/sequences/$i $i; done && \
#     for i in $(seq 38 57); do ln -s ../../synth_kitti_more/sequences/$i $((22+i)); done
#   (train: residential 15-27, real-like 38-43 and the old sensor's streets 38-57 as 60-79; val: 28-29 and 44-45,
#   as before)
stage: refine
spec: kitti
seed: 8
device: auto
threads: 1
out: runs/refine_kitti_streets_more
data:
  model: runs/kitti_streets       # the pipeline whose completions the head refines: models/kitti with the stage 1
                                  # of structure_kitti_streets.yaml (its stages' sha256 are kept)
  root: data/synth_kitti_head2
  train_sequences: ["15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "38", "39", "40", "41", "42", "43", "60", "61", "62", "63", "64", "65", "66", "67", "68", "69", "70", "71", "72", "73", "74", "75", "76", "77", "78", "79"]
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

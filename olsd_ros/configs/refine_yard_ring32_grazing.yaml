# The 32-ring yard head (refine_yard_ring32.yaml, shipped in models/ring32/refine) continued on the completions of
# the same pipeline carving with the grazing margin (grid/carving.py MARGINS: the voxel margin carves 15.8% of the
# held-out yards' occupied voxels, the grazing one 1.1%; `olsd carving`), so that the head learns to fill the
# terrain the old carving forced empty:
#   mkdir -p runs/ring32_grazing && cp -r models/ring32/structure runs/ring32_grazing/
#   printf 'vae: ../../models/kitti/vae\nlatent: ../../models/kitti/latent\nsegment: ../../models/kitti/segment\n' \
#     > runs/ring32_grazing/stages.yaml
#   printf 'carving_margin: grazing\nstructure_steps: 1\nlatent_steps: 1\n' > runs/ring32_grazing/defaults.yaml
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32_grazing.yaml --init-from models/ring32/refine
# Its control, the same steps on the voxel margin (runs/ring32 of refine_yard_ring32.yaml):
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32.yaml --init-from models/ring32/refine \
#     --seed 23 --out runs/refine_yard_ring32_control
# Data: data/synth_kitti_yard_head of refine_yard_ring32.yaml.
stage: refine
spec: kitti
seed: 23
device: auto
threads: 1
out: runs/refine_yard_ring32_grazing
data:
  model: runs/ring32_grazing      # the yard pipeline carving with the grazing margin (its sha256s and margin are kept)
  root: data/synth_kitti_yard_head
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["14", "15"]
  cache: runs/refine_cache_yard_ring32_grazing
  val_cache: runs/refine_cache_yard_ring32_grazing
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

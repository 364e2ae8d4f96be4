# The 32-ring yard pipeline given kitti's fourteenth-stop recipe (models/kitti/README.md): the yard baseline's
# network as the front end (models/ring32/lmscnet of the tenth stop, sha256 b762c8b0...; since the sixteenth stop
# the dir holds its continuation, `git show 383b782^:models/ring32/lmscnet/model.safetensors` gives it back), its
# own completion filling what the decoded one leaves empty and the scan did not carve (front_end_fill), and the
# yard head continued on those filled completions with the keep term (sixteenth stop: not kept, ring32 card):
#   mkdir -p runs/ring32_fill && printf '%s\n' 'carving_margin: grazing' 'structure_steps: 1' 'latent_steps: 1' \
#     'front_end_fill: true' > runs/ring32_fill/defaults.yaml && printf '%s\n' 'vae: ../../models/kitti/vae' \
#     'structure: ../../models/ring32/structure' 'latent: ../../models/ring32/latent' \
#     'segment: ../../models/ring32/lmscnet' > runs/ring32_fill/stages.yaml
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32_fill.yaml --init-from models/ring32/refine
#   olsd refine eval --head runs/refine_yard_ring32_fill/model --cache runs/refine_cache_yard_ring32_fill \
#     --sequences 14 15 --thresholds 0.4 0.5 0.6
# Data: data/synth_kitti_yard_head of refine_yard_ring32.yaml.
stage: refine
spec: kitti
seed: 41
device: auto
threads: 1
out: runs/refine_yard_ring32_fill
data:
  model: runs/ring32_fill         # the yard pipeline with the baseline's network as front end and its fill
  root: data/synth_kitti_yard_head
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["14", "15"]
  cache: runs/refine_cache_yard_ring32_fill
  val_cache: runs/refine_cache_yard_ring32_fill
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

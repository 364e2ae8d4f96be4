# The 32-ring yard head (shipped in models/ring32/refine) continued on the completions of the pipeline with the
# stage 2 continued on the yards (latent_yard_ring32.yaml) and kitti's VAE whose decoder was trained on a frozen
# encoder (vae_kitti_decoder.yaml, models/kitti/next/vae), which ship with it:
#   mkdir -p runs/ring32_next && cp models/ring32/defaults.yaml runs/ring32_next/ && printf '%s\n' \
#     'vae: ../../models/kitti/next/vae' 'structure: ../../models/ring32/structure' \
#     'latent: ../latent_yard_ring32/model' 'segment: ../../models/kitti/segment' > runs/ring32_next/stages.yaml
#   olsd train refine --config olsd_ros/configs/refine_yard_ring32_stage2.yaml --init-from models/ring32/refine
#   olsd refine eval --head runs/refine_yard_ring32_stage2/model --cache runs/refine_cache_yard_ring32_stage2 \
#     --sequences 14 15 --thresholds 0.4 0.5 0.6
# Data: data/synth_kitti_yard_head of refine_yard_ring32.yaml.
stage: refine
spec: kitti
seed: 29
device: auto
threads: 1
out: runs/refine_yard_ring32_stage2
data:
  model: runs/ring32_next         # the yard pipeline with the yard stage 2 (sha256s and margin kept)
  root: data/synth_kitti_yard_head
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13"]
  val_sequences: ["14", "15"]
  cache: runs/refine_cache_yard_ring32_stage2
  val_cache: runs/refine_cache_yard_ring32_stage2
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

# The kitti head for a pipeline of three candidates: generation's stage 1 (models/candidates/structure_kitti_gen,
# part 6), the wider patch decoder (models/kitti/next_vae: its encoder is the shipped one, so the latents and stage
# 2 stay valid) and bf16 decoding (defaults.yaml decoder_bf16: the patch decoder's GEMMs in bfloat16 where the CPU
# runs them natively; same reconstruction, about half the decoder's time). The head is tied to the stages' sha256,
# so it is continued on this pipeline's completions; from the shipped head, on the thin-truth pairs (shipped as
# models/kitti/refine at the nineteenth stop, with the two candidates as vae/ and structure/: the commands below
# name the dirs of revision 84e05db; today `data.model: models/kitti` is the same pipeline):
#   mkdir -p runs/kitti_next && (cat models/kitti/defaults.yaml; echo 'decoder_bf16: true') \
#     > runs/kitti_next/defaults.yaml && printf '%s\n' 'vae: ../../models/kitti/next_vae' 'structure: ../../models/candidates/structure_kitti_gen' \
#     'latent: ../../models/kitti/latent' 'segment: ../../models/kitti/segment' > runs/kitti_next/stages.yaml
#   olsd train refine --config olsd_ros/configs/refine_kitti_next.yaml --init-from models/kitti/refine
#   olsd refine eval --head runs/refine_kitti_next/model --cache runs/refine_cache_kitti_next \
#     --sequences 28 29 44 45 --thresholds 0.45 0.5 0.55
# Data: data/synth_kitti_thin of refine_kitti_thin.yaml.
stage: refine
spec: kitti
seed: 43
device: auto
threads: 1
out: runs/refine_kitti_next
data:
  model: runs/kitti_next           # the candidates' pipeline dir (header)
  root: data/synth_kitti_thin
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_next
  val_cache: runs/refine_cache_kitti_next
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

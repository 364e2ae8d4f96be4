# The kitti head for the candidate stage 1 with two blocks per level (models/candidates/structure_kitti_gen_deep,
# structure_kitti_gen_deep.yaml): the head is tied to the stages' sha256, so shipping that stage 1 needs the head
# continued on its completions. From the shipped head, on the thin-truth pairs, the other stages the shipped ones:
#   mkdir -p runs/kitti_deep && cp models/kitti/defaults.yaml runs/kitti_deep/ && printf '%s\n' \
#     'vae: ../../models/kitti/vae' 'structure: ../../models/candidates/structure_kitti_gen_deep' \
#     'latent: ../../models/kitti/latent' 'segment: ../../models/kitti/segment' > runs/kitti_deep/stages.yaml
#   olsd train refine --config olsd_ros/configs/refine_kitti_s1deep.yaml --init-from models/kitti/refine
#   olsd refine eval --head runs/refine_kitti_s1deep/model --cache runs/refine_cache_kitti_s1deep \
#     --sequences 28 29 44 45 --thresholds 0.45 0.5 0.55
# Data: data/synth_kitti_thin of refine_kitti_thin.yaml. (Trained at the twentieth stop under the name
# refine_kitti_deep.yaml, out and cache runs/refine_kitti_deep and runs/refine_cache_kitti_deep; renamed after,
# that name being the fifth stop's deeper head.)
stage: refine
spec: kitti
seed: 44
device: auto
threads: 1
out: runs/refine_kitti_s1deep
data:
  model: runs/kitti_deep           # the candidate's pipeline dir (header)
  root: data/synth_kitti_thin
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "30", "31", "32", "33", "34", "35"]
  val_sequences: ["28", "29", "44", "45"]
  cache: runs/refine_cache_kitti_s1deep
  val_cache: runs/refine_cache_kitti_s1deep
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

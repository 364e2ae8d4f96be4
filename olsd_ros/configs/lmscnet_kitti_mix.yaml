# The LMSCNet-style baseline (lmscnet_kitti_hdl64e_more.yaml) continued on the refinement head's pairs of
# refine_kitti_mix.yaml, beside the head's training and for at least its wall clock (cache build included):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_kitti_mix.yaml --init-from models/kitti/lmscnet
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
stage: lmscnet
spec: kitti
seed: 6
device: auto
threads: 1
out: runs/lmscnet_kitti_mix
data:
  root: data/synth_kitti_mix
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29", "44", "45"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 3000
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 500
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

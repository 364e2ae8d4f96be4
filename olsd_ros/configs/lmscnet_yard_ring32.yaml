# The LMSCNet-style baseline for the 32-ring sensor on yards (issue 13, item 6): the shipped kitti baseline
# continued on the pairs of both our yard stages (stage 1's yards and the refinement head's), for at least their
# wall clock (stage 1 2138 s, the head's cache 119 s and run 1363 s; 3300 steps take about 3600-3900 s here):
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_yard_ring32.yaml --init-from models/kitti/lmscnet
#   olsd train lmscnet --config olsd_ros/configs/lmscnet_yard_ring32.yaml --resume      # to continue
# Data (the commands of the first two are in structure_yard_ring32.yaml and refine_yard_ring32.yaml):
#   mkdir -p data/synth_kitti_yard_all/sequences && cd data/synth_kitti_yard_all/sequences && \
#     for i in $(seq -w 0 29); do ln -s ../../synth_kitti_yard_train/sequences/$i $i; done && \
#     for i in $(seq 0 13); do ln -s ../../synth_kitti_yard_head/sequences/$(printf %02d $i) $((30+i)); done
#   (train: stage 1's yards 00-27 and the head's 00-13 as 30-43; val: stage 1's validation yards 28-29)
stage: lmscnet
spec: kitti
seed: 12
device: auto
threads: 1
out: runs/lmscnet_yard_ring32
data:
  root: data/synth_kitti_yard_all
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "30", "31", "32", "33", "34", "35", "36", "37", "38", "39", "40", "41", "42", "43"]
  val_sequences: ["28", "29"]
  augment: true
  crop: [128, 128]                # random crops for training (a quarter of the scene); evaluation: whole scenes
model:
  channels: [16, 32, 48, 64]      # 2D U-Net over the BEV (256x256, 32 height channels in): 256, 128, 64, 32
  groups: 8
  head_channels: 4                # features per voxel of the 3D head
  head_dilations: [1]             # one residual 3x3x3 conv per entry
train:
  steps: 3300
  batch_size: 2
  lr: 0.0005
  weight_decay: 0.01
  warmup_steps: 50
  grad_clip: 1.0
  ema_decay: 0.99
  num_workers: 1
  eval_every: 550
  ckpt_every: 100
  log_every: 20
  eval_batches: 10

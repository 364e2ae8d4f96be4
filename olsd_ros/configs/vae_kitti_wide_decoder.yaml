# The kitti VAE's decoder with a wider patch decoder (hidden 32 against the encoder's 16: its MLP was 32 wide for
# the 16 voxels x 20 classes of a patch), on the shipped encoder copied and frozen (model.encoder_from): every grid
# keeps its latents, so stages 1 and 2 stay valid; the refinement head reads the decoder's output and is continued
# on its completions before the VAE ships. The graph part of the decoder starts from the shipped one, the patch
# decoder fresh (--init-from keeps resized decoder tensors at their initialization). Aim: the thin classes (pole,
# sign, person, bicycle) the shipped decoder leaves at 0.1-0.4 IoU (models/kitti/README.md, VAE section).
#   olsd train vae --config olsd_ros/configs/vae_kitti_wide_decoder.yaml --init-from models/kitti/vae
# Data: data/synth_kitti_s1gen of structure_kitti_gen.yaml (the 30 training streets, the real-like sensor's 30-35
# and 100 one-frame streets of seed 150); validation on the real-like sensor's 44-45 of data/synth_kitti_mix
# (held-out figures come from `olsd vae eval` on data/synth_kitti_val).
stage: vae
spec: kitti
seed: 25
device: auto
threads: 1                 # two runs share the 2 cores of the training machine
out: runs/vae_kitti_wide_decoder
data:
  root: data/synth_kitti_s1gen
  train_sequences: ["00", "01", "02", "03", "04", "05", "06", "07", "08", "09", "10", "11", "12", "13", "14",
                    "15", "16", "17", "18", "19", "20", "21", "22", "23", "24", "25", "26", "27", "28", "29",
                    "30", "31", "32", "33", "34", "35",
                    "100", "101", "102", "103", "104", "105", "106", "107", "108", "109", "110", "111", "112",
                    "113", "114", "115", "116", "117", "118", "119", "120", "121", "122", "123", "124", "125",
                    "126", "127", "128", "129", "130", "131", "132", "133", "134", "135", "136", "137", "138",
                    "139", "140", "141", "142", "143", "144", "145", "146", "147", "148", "149", "150", "151",
                    "152", "153", "154", "155", "156", "157", "158", "159", "160", "161", "162", "163", "164",
                    "165", "166", "167", "168", "169", "170", "171", "172", "173", "174", "175", "176", "177",
                    "178", "179", "180", "181", "182", "183", "184", "185", "186", "187", "188", "189", "190",
                    "191", "192", "193", "194", "195", "196", "197", "198", "199"]
  val_root: data/synth_kitti_mix
  val_sequences: ["44", "45"]
  crop: [128, 128]
model:
  depth_stop: 5
  channels: [32, 64]
  latent_dim: 16
  resblocks: 1
  groups: 8
  patch_embed: 16
  patch_hidden: 16
  decoder_patch_hidden: 32
  encoder_from: models/kitti/vae
  loss: {beta: 0.001, split_weight: 1.0, class_weight_power: 0.2}
train:
  steps: 4000
  batch_size: 2
  lr: 0.0005
  warmup_steps: 100
  ema_decay: 0.995
  num_workers: 0
  eval_every: 500
  ckpt_every: 100
  log_every: 10
  eval_batches: 3

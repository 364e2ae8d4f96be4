# Parameters of `ros2 run olsd_ros completion_node` (defaults shown; see olsd_ros/node/params.py).
# Use: ros2 run olsd_ros completion_node --ros-args --params-file completion.yaml
# or the launch file beside this one. read-only = fixed at start-up.
completion_node:
  ros__parameters:
    scene: kitti               # read-only; kitti or indoor: grid, voxel size and taxonomy of the models
    model_dir: ""              # read-only; folder with vae/, structure/, latent/; "" = the shipped models of scene
    device: auto               # read-only; auto (cuda when available), cpu or cuda
    structure_steps: 0         # 0..1000 diffusion steps of the structure stage; 0 = the model dir's defaults.yaml
    latent_steps: 0            # 0..1000 diffusion steps of the latent stage (kitti models 1 + 1, indoor 3 + 3)
    mask_mode: tristate        # tristate (hits and ray-carved free space) or occupied (hits only)
    conditioning: auto         # both stages: learned (scan-conditioned models), blend, both; auto = measured default
    guidance: 1.0              # 0..20 classifier-free guidance scale of a learned conditioning (1 = none)
    segment: true              # no label field: label hit voxels with the model dir's segment/ front end
    refine: true               # re-label the completion with the model dir's refine/ head (scan-aware)
    use_labels: true           # use the cloud's integer `label` field (raw taxonomy ids) when it has one
    seed: 0                    # 0..2^31-1 sampler seed
    max_range: 0.0             # m; drop points farther from the sensor; 0 = no limit
    min_range: 0.0             # m; drop points nearer to the sensor (the robot's own body); 0 = keep all
    frame_id: ""               # output frame; "" = the input cloud's frame
    publish_markers: true      # ~/semantic_markers, only while subscribed
    marker_rate_hz: 1.0        # (0, 100] most marker arrays per second
    publish_observed: false    # also publish ~/observed (the voxelized input)
    queue_size: 1              # read-only; 1..16 scans waiting for inference (oldest dropped)
    num_samples: 1             # 1..8 completions per scan; > 1: their agreement is the `confidence` field
    fuse: true                 # read-only; fuse completions into ~/fused_map (a sliding window in odom_frame)
    odom_frame: odom           # read-only; fixed frame of the fused map
    pose_source: auto          # read-only; tf, odom (nav_msgs/Odometry on ~/odom); auto = tf if tf2_ros is there
    sensor_offset: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # read-only; odom source: x y z roll pitch yaw of the cloud's
                               # frame in the odometry's child frame (zeros: the odometry is the sensor's)
    fused_size_m: 128.0        # read-only; square window of the fused map around the sensor (m)
    fused_height_m: 8.0        # read-only; its height (m), from 2.6 m below the sensor
    fused_voxel: 0.2           # read-only; its voxel edge (m)
    fused_rate_hz: 1.0         # (0, 50] most ~/fused_map and ~/fused_markers messages per second

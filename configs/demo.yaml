# The demo pipeline: the real Kinect frame of datasets/pcl_people through the
# per-view chain (depth decode, features, part scoring, 3DPS) with the default
# model (models/README.md: trained on the synthetic sv-ct preset). Run from anywhere:
#   orpose run configs/demo.yaml
#   orpose status configs/demo.yaml
# Relative paths below are relative to this file (pipeline/pipeline_config.h).

# Executor and cache settings come from the site defaults; anything set here wins.
include: site-defaults.yaml

# Cache (cache/<stage>/<key>/) and run records (runs/<run-id>/) go here:
# <repo>/workspace, which .gitignore leaves out.
workspace: ../workspace
# The recording: one camera (cam1), one frame group, depth registered to color.
recording: ../datasets/pcl_people

shards:
  # Frame groups per shard; one frame here, so one shard per view whatever the value.
  frames_per_shard: 50

select:
  # All frame groups ([begin, end); [] = all).
  frames: []
  # All cameras ([] = all; camera indices otherwise).
  views: []

stages:
  # Stage 1 (MISSION.md): 16-bit depth to metric float depth, 7x7 median,
  # back-projection; one EXR per view-frame (stages/depth_decode/depth_decode.h).
  depth_decode:
    # Median window in pixels, odd; 7 as in the thesis §6.2.4.2 (1 = off).
    median_window: 7
    # Readings nearer / farther than these (metres) are invalid (NaN), the
    # Kinect v1's working range.
    min_depth_m: 0.4
    max_depth_m: 8.0
    # Depth -> color registration: the recording says its depth is registered,
    # so "auto" does nothing here.
    register_to_color: auto
    # Also write P.X, P.Y, P.Z: every valid pixel in the room frame (floor z = 0).
    write_points: true
    # Lossless EXR compression (part of the cache key: it changes the bytes).
    compression: zip
  # Stage 2 (MISSION.md): the feature pyramid per view-frame, 6x6-pixel cells
  # (§5.3.2); I-HOG on intensity + HDD on the filtered depth, the thesis's
  # default set (stages/features/features_stage.h lists every option).
  features:
    descriptors: [ihog, hdd]
    # Pyramid levels per octave: the default model was trained at 5 (FMP
    # trains at 5 and tests at 10; 10 doubles the 3DPS time).
    levels_per_octave: 5
    # Per pixel only the levels its depth calls for (thesis §5.2.5's use of
    # depth for scale): the default model took every positive at the level
    # where a 1.7 m reference person at its depth is 200 px tall
    # (stages/train/training_data.h), so [1.7, 1.7] m with no margin is the
    # scale it was trained at. On the held-out sv-ct frames this is both the
    # most accurate and the fastest setting measured (models/README.md:
    # PCK 22.8 against 16.4 for the full pyramid, AP 0.111 against 0.045;
    # 182 against 397 ms per view-frame on one core, orpose_bench_detect).
    # Set pyramid: full for the thesis's exhaustive search over every level.
    pyramid: depth_guided
    person_height_m: [1.7, 1.7]
    margin_levels: 0
    model_height_px: 200
  # Stage 3: the model's part templates over every level -> score maps
  # (stages/pose3dps/score_maps.h).
  part_scoring:
    model: ../models/sv-ct-ihog-hdd-psi3d4.json
  # Stage 4: 3D pictorial structures (§5.2.4-5.2.5): exact tree DP with the
  # model's psi3D^4 pairwise term, Alg. 5.1's neighbourhood map, FMP NMS;
  # skeleton candidates as JSON and, with overlay_people, a JPEG with the
  # best skeletons drawn on the colour frame.
  pose3dps:
    model: ../models/sv-ct-ihog-hdd-psi3d4.json
    # Root-score threshold: the SVM puts people above +1 and background
    # below -1 (stages/train/dual_qp.h).
    threshold: 0
    overlay_people: 5

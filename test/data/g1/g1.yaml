# Robot configuration of 'g1_29dof_rev_1_0', written by fit_capsules from package://self_collision_avoidance/test/data/g1/g1_29dof_rev_1_0.urdf:
#   fit_capsules test/data/g1/g1_29dof_rev_1_0.urdf --visual-fallback --out test/data/g1/g1.yaml
# Schema: include/self_collision_avoidance/robot_config.h (zones .. rest_posture) and the component
# sections copied from package://self_collision_avoidance/config/humanoid.yaml, which documents them.
# Every primitive contains its link's geometry (coarse contains fine contains geometry); coordinates are
# rounded outwards to 0.1 mm. Metrics: primitive volume / geometry volume, and the largest distance from
# the primitives' surface to the geometry (how far the model stands out of the real body).
# No geometry (no segment): imu_in_pelvis d435_link imu_in_torso mid360_link

# Paper Section V (from the template).
zones: {warning: 0.1, yellow: 0.05, red: 0.003}

# The URDF's root link has mass: its base floats. The paper's walking DOFs (Section IV) are a
# virtual planar base from odom to the root, at the standing height (the lowest
# segment point on z = 0 at the rest posture).
floating_base:
  frame: odom
  joints: {x: walk_x, y: walk_y, yaw: walk_yaw}
  height: 0.7919

segments:
  - link: pelvis  # visual: 1 mesh; trunk link
    coarse: {type: capsule, a: [0, 0.0051, -0.0581], b: [-0.0005, 0, -0.1033], radius: 0.078}  # volume 1.82 x geometry, max protrusion 33.4 mm
    fine:  # 1 primitive: volume 1.82 x geometry, max protrusion 33.4 mm
      - {type: capsule, a: [0, 0.0051, -0.0581], b: [-0.0005, 0, -0.1033], radius: 0.078}
  - link: left_hip_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0016, 0.0236, -0.0074], b: [0.0026, 0.0514, -0.0307], radius: 0.0583}  # volume 2.09 x geometry, max protrusion 34.5 mm
    fine:  # 2 primitives: volume 1.76 x geometry (Monte Carlo), max protrusion 27 mm
      - {type: capsule, a: [-0.0109, 0.0068, 0.022], b: [0.0232, 0.0124, 0.0248], radius: 0.0161}
      - {type: capsule, a: [0, 0.0369, -0.0189], b: [0.003, 0.0516, -0.0305], radius: 0.0577}
  - link: left_hip_roll_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0433, 0.0001, -0.0126], b: [0.0272, 0, -0.1147], radius: 0.0624}  # volume 2.15 x geometry, max protrusion 52.6 mm
    fine:  # 2 primitives: volume 1.58 x geometry (Monte Carlo), max protrusion 39 mm
      - {type: capsule, a: [0.0433, 0.0002, -0.0007], b: [0.0155, 0.0003, -0.1129], radius: 0.0504}
      - {type: capsule, a: [0.0494, -0.0003, -0.0091], b: [0.0413, -0.0002, -0.1082], radius: 0.0493}
  - link: left_hip_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0013, 0, -0.021], b: [-0.0705, -0.0068, -0.1752], radius: 0.0606}  # volume 1.6 x geometry, max protrusion 39.2 mm
    fine:  # 1 primitive: volume 1.6 x geometry, max protrusion 39.2 mm
      - {type: capsule, a: [0.0013, 0, -0.021], b: [-0.0705, -0.0068, -0.1752], radius: 0.0606}
  - link: left_knee_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0098, 0.0011, 0.0017], b: [0.009, 0.0005, -0.2646], radius: 0.0578}  # volume 2.23 x geometry, max protrusion 47.1 mm
    fine:  # 2 primitives: volume 1.91 x geometry (Monte Carlo), max protrusion 47.3 mm
      - {type: capsule, a: [0.0098, 0.0011, 0.0017], b: [0.0093, 0.0007, -0.1761], radius: 0.0577}
      - {type: capsule, a: [0.0093, 0.0007, -0.2151], b: [0.0138, 0.0003, -0.2813], radius: 0.0404}
  - link: left_ankle_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0004, 0.0003, -0.0034], b: [-0.0074, 0.0007, -0.0162], radius: 0.0193}  # volume 2.97 x geometry, max protrusion 12.9 mm
    fine:  # 1 primitive: volume 2.97 x geometry, max protrusion 12.9 mm
      - {type: capsule, a: [-0.0004, 0.0003, -0.0034], b: [-0.0074, 0.0007, -0.0162], radius: 0.0193}
  - link: left_ankle_roll_link  # collision: 4 spheres
    coarse: {type: capsule, a: [-0.0334, 0, -0.03], b: [0.12, 0, -0.03], radius: 0.0351}  # volume 380.2 x geometry (Monte Carlo), max protrusion 89.2 mm; WARNING: the coarse primitive is 380.2 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 3 primitives: volume 2.57 x geometry (Monte Carlo), max protrusion 20.5 mm
      - {type: capsule, a: [-0.05, -0.025, -0.03], b: [-0.05, 0.025, -0.03], radius: 0.005}
      - {type: sphere, center: [0.12, 0.03, -0.03], radius: 0.005}
      - {type: sphere, center: [0.12, -0.03, -0.03], radius: 0.005}
  - link: pelvis_contour_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0005, 0.0001, -0.0596], b: [0.0008, -0.0005, -0.0762], radius: 0.0788}  # volume 1.79 x geometry, max protrusion 46.4 mm
    fine:  # 1 primitive: volume 1.79 x geometry, max protrusion 46.4 mm
      - {type: capsule, a: [-0.0005, 0.0001, -0.0596], b: [0.0008, -0.0005, -0.0762], radius: 0.0788}
  - link: right_hip_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0074, -0.0322, -0.0101], b: [0.0013, -0.0523, -0.032], radius: 0.0575}  # volume 1.92 x geometry, max protrusion 34.6 mm
    fine:  # 1 primitive: volume 1.92 x geometry, max protrusion 34.6 mm
      - {type: capsule, a: [0.0074, -0.0322, -0.0101], b: [0.0013, -0.0523, -0.032], radius: 0.0575}
  - link: right_hip_roll_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0422, -0.0001, -0.0123], b: [0.0266, -0.0009, -0.1147], radius: 0.0618}  # volume 2.1 x geometry, max protrusion 52 mm
    fine:  # 2 primitives: volume 1.59 x geometry (Monte Carlo), max protrusion 38.8 mm
      - {type: capsule, a: [0.0427, 0.0001, -0.0008], b: [0.0151, -0.0002, -0.113], radius: 0.0501}
      - {type: capsule, a: [0.0477, -0.0005, -0.0076], b: [0.0387, -0.0012, -0.1091], radius: 0.0506}
  - link: right_hip_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0013, 0, -0.0218], b: [-0.0711, 0.0055, -0.1739], radius: 0.0609}  # volume 1.61 x geometry, max protrusion 38.2 mm
    fine:  # 1 primitive: volume 1.61 x geometry, max protrusion 38.2 mm
      - {type: capsule, a: [0.0013, 0, -0.0218], b: [-0.0711, 0.0055, -0.1739], radius: 0.0609}
  - link: right_knee_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0097, -0.0012, 0.0023], b: [0.009, -0.0008, -0.2646], radius: 0.0579}  # volume 2.23 x geometry, max protrusion 48 mm
    fine:  # 2 primitives: volume 1.92 x geometry (Monte Carlo), max protrusion 48.1 mm
      - {type: capsule, a: [0.0097, -0.0012, 0.0023], b: [0.0093, -0.0009, -0.1777], radius: 0.0577}
      - {type: capsule, a: [0.0094, -0.0006, -0.2168], b: [0.0133, -0.0003, -0.2816], radius: 0.0403}
  - link: right_ankle_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0003, -0.0001, -0.0041], b: [-0.0076, -0.0005, -0.0171], radius: 0.0188}  # volume 2.88 x geometry, max protrusion 12.2 mm
    fine:  # 1 primitive: volume 2.88 x geometry, max protrusion 12.2 mm
      - {type: capsule, a: [0.0003, -0.0001, -0.0041], b: [-0.0076, -0.0005, -0.0171], radius: 0.0188}
  - link: right_ankle_roll_link  # collision: 4 spheres
    coarse: {type: capsule, a: [-0.0334, 0, -0.03], b: [0.12, 0, -0.03], radius: 0.0351}  # volume 380.2 x geometry (Monte Carlo), max protrusion 89.2 mm; WARNING: the coarse primitive is 380.2 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 3 primitives: volume 2.57 x geometry (Monte Carlo), max protrusion 20.5 mm
      - {type: capsule, a: [-0.05, -0.025, -0.03], b: [-0.05, 0.025, -0.03], radius: 0.005}
      - {type: sphere, center: [0.12, 0.03, -0.03], radius: 0.005}
      - {type: sphere, center: [0.12, -0.03, -0.03], radius: 0.005}
  - link: waist_yaw_link  # visual: 1 mesh; trunk link
    coarse: {type: capsule, a: [-0.0081, -0.0011, 0.0123], b: [0.0225, 0.0009, 0.0156], radius: 0.0482}  # volume 3.08 x geometry, max protrusion 35.4 mm; WARNING: the coarse primitive is 3.1 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 10 primitives: volume 1.88 x geometry (Monte Carlo), max protrusion 23.5 mm
      - {type: capsule, a: [-0.0326, -0.0187, 0.0081], b: [-0.0339, -0.0025, 0.0241], radius: 0.0177}
      - {type: capsule, a: [-0.0306, 0.0149, 0.0078], b: [-0.0322, 0.0027, 0.0194], radius: 0.0194}
      - {type: capsule, a: [-0.0169, -0.0233, 0.0077], b: [-0.0176, 0.0023, 0.0344], radius: 0.0213}
      - {type: capsule, a: [-0.017, 0.0185, 0.0075], b: [-0.0157, 0.0123, 0.0245], radius: 0.0252}
      - {type: capsule, a: [0.0008, -0.0227, 0.0111], b: [-0.0034, -0.0026, 0.0335], radius: 0.0233}
      - {type: capsule, a: [0.0017, 0.0194, 0.0092], b: [-0.0028, 0.0071, 0.0254], radius: 0.0258}
      - {type: capsule, a: [0.0194, -0.0234, 0.0123], b: [0.0099, -0.002, 0.0316], radius: 0.0239}
      - {type: capsule, a: [0.0175, 0.0192, 0.0011], b: [0.0124, 0.0196, 0.0277], radius: 0.0248}
      - {type: capsule, a: [0.0306, -0.0022, 0.0275], b: [0.0325, -0.0212, 0.0168], radius: 0.0238}
      - {type: sphere, center: [0.0306, 0.0151, 0.0203], radius: 0.0281}
  - link: waist_roll_link  # visual: 1 mesh; trunk link
    coarse: {type: capsule, a: [0.004, -0.0001, 0.0004], b: [-0.0041, 0.0004, 0.0003], radius: 0.0143}  # volume 1.47 x geometry, max protrusion 4.3 mm
    fine:  # 2 primitives: volume 1.46 x geometry (Monte Carlo), max protrusion 4.3 mm
      - {type: sphere, center: [-0.0042, 0.0004, 0.0003], radius: 0.0142}
      - {type: sphere, center: [0.004, -0.0001, 0.0004], radius: 0.0143}
  - link: torso_link  # collision: 1 mesh; trunk link
    coarse: {type: capsule, a: [0.0052, 0.0023, 0.0822], b: [0.009, 0.0013, 0.2464], radius: 0.1225}  # volume 2.15 x geometry, max protrusion 65.8 mm
    fine:  # 2 primitives: volume 1.42 x geometry (Monte Carlo), max protrusion 32.7 mm
      - {type: capsule, a: [0.0045, -0.0217, 0.0567], b: [0.0087, -0.0337, 0.2463], radius: 0.0874}
      - {type: capsule, a: [0.0045, 0.033, 0.0546], b: [0.009, 0.0426, 0.2457], radius: 0.0811}
  - link: head_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0072, -0.0005, 0.361], b: [0.0045, 0.0032, 0.4449], radius: 0.0938}  # volume 2.12 x geometry, max protrusion 57.1 mm
    fine:  # 3 primitives: volume 1.46 x geometry (Monte Carlo), max protrusion 31.3 mm
      - {type: capsule, a: [-0.0046, -0.0301, 0.3576], b: [-0.0068, 0.0294, 0.3596], radius: 0.0638}
      - {type: capsule, a: [-0.0033, -0.0199, 0.4145], b: [-0.0023, 0.0197, 0.4155], radius: 0.0717}
      - {type: capsule, a: [0.0248, -0.0003, 0.4619], b: [-0.0101, -0.0007, 0.467], radius: 0.0669}
  - link: left_shoulder_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.025, 0.04, -0.01], b: [-0.025, 0.04, -0.01], radius: 0.03}  # volume 1.8 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 1.8 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [0.025, 0.04, -0.01], b: [-0.025, 0.04, -0.01], radius: 0.03}
  - link: left_shoulder_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [-0.004, 0.006, -0.038], b: [-0.004, 0.006, -0.068], radius: 0.03}  # volume 2.33 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 2.33 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [-0.004, 0.006, -0.038], b: [-0.004, 0.006, -0.068], radius: 0.03}
  - link: left_shoulder_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0003, 0.0017, 0.0037], b: [0.0153, -0.0055, -0.0873], radius: 0.0446}  # volume 1.57 x geometry, max protrusion 17.8 mm
    fine:  # 1 primitive: volume 1.57 x geometry, max protrusion 17.8 mm
      - {type: capsule, a: [-0.0003, 0.0017, 0.0037], b: [0.0153, -0.0055, -0.0873], radius: 0.0446}
  - link: left_elbow_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0003, 0.0131, -0.0043], b: [0.0807, 0.0006, -0.012], radius: 0.0373}  # volume 1.73 x geometry, max protrusion 28.1 mm
    fine:  # 1 primitive: volume 1.73 x geometry, max protrusion 28.1 mm
      - {type: capsule, a: [-0.0003, 0.0131, -0.0043], b: [0.0807, 0.0006, -0.012], radius: 0.0373}
  - link: left_wrist_roll_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0008, -0.0006, 0.0003], b: [0.0386, -0.0003, 0.0003], radius: 0.032}  # volume 1.93 x geometry, max protrusion 31 mm
    fine:  # 1 primitive: volume 1.93 x geometry, max protrusion 31 mm
      - {type: capsule, a: [0.0008, -0.0006, 0.0003], b: [0.0386, -0.0003, 0.0003], radius: 0.032}
  - link: left_wrist_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0021, -0.0002, -0.0007], b: [0.0467, -0.0006, -0.0004], radius: 0.035}  # volume 1.51 x geometry, max protrusion 11.4 mm
    fine:  # 1 primitive: volume 1.51 x geometry, max protrusion 11.4 mm
      - {type: capsule, a: [-0.0021, -0.0002, -0.0007], b: [0.0467, -0.0006, -0.0004], radius: 0.035}
  - link: left_wrist_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0002, 0.0002, -0.0001], b: [0.0357, 0.0006, -0.0001], radius: 0.0315}  # volume 1.79 x geometry, max protrusion 25.2 mm
    fine:  # 1 primitive: volume 1.79 x geometry, max protrusion 25.2 mm
      - {type: capsule, a: [-0.0002, 0.0002, -0.0001], b: [0.0357, 0.0006, -0.0001], radius: 0.0315}
  - link: left_rubber_hand  # visual: 1 mesh
    coarse: {type: capsule, a: [0.0327, 0.0003, 0.0188], b: [0.108, -0.024, 0.0065], radius: 0.0567}  # volume 4.04 x geometry, max protrusion 42.8 mm; WARNING: the coarse primitive is 4 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 2 primitives: volume 2.22 x geometry (Monte Carlo), max protrusion 29.2 mm
      - {type: capsule, a: [0.0303, 0.0022, 0.0005], b: [0.1166, -0.0243, -0.01], radius: 0.038}
      - {type: capsule, a: [0.0375, -0.0009, 0.0491], b: [0.1221, -0.028, 0.0334], radius: 0.0259}
  - link: logo_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0382, 0.0002, 0.2704], b: [-0.072, -0.0002, 0.2712], radius: 0.0765}  # volume 8 x geometry, max protrusion 75.3 mm; WARNING: the coarse primitive is 8 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 3 primitives: volume 2.45 x geometry (Monte Carlo), max protrusion 29.8 mm
      - {type: capsule, a: [0.0583, 0.0458, 0.2712], b: [-0.0722, 0.0496, 0.2716], radius: 0.0265}
      - {type: capsule, a: [0.0649, 0.0005, 0.2703], b: [-0.0722, 0.0004, 0.2721], radius: 0.0304}
      - {type: capsule, a: [0.0596, -0.0446, 0.2697], b: [-0.0713, -0.0499, 0.2711], radius: 0.0267}
  - link: right_shoulder_pitch_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [0.025, -0.04, -0.01], b: [-0.025, -0.04, -0.01], radius: 0.03}  # volume 1.8 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 1.8 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [0.025, -0.04, -0.01], b: [-0.025, -0.04, -0.01], radius: 0.03}
  - link: right_shoulder_roll_link  # collision: 1 cylinder
    coarse: {type: capsule, a: [-0.004, -0.006, -0.038], b: [-0.004, -0.006, -0.068], radius: 0.03}  # volume 2.33 x geometry, max protrusion 29.9 mm
    fine:  # 1 primitive: volume 2.33 x geometry, max protrusion 29.9 mm
      - {type: capsule, a: [-0.004, -0.006, -0.038], b: [-0.004, -0.006, -0.068], radius: 0.03}
  - link: right_shoulder_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0002, -0.0018, 0.0035], b: [0.0155, 0.0058, -0.0872], radius: 0.0446}  # volume 1.57 x geometry, max protrusion 17.7 mm
    fine:  # 1 primitive: volume 1.57 x geometry, max protrusion 17.7 mm
      - {type: capsule, a: [-0.0002, -0.0018, 0.0035], b: [0.0155, 0.0058, -0.0872], radius: 0.0446}
  - link: right_elbow_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0003, -0.0131, -0.0043], b: [0.0807, -0.0006, -0.012], radius: 0.0373}  # volume 1.73 x geometry, max protrusion 28.1 mm
    fine:  # 1 primitive: volume 1.73 x geometry, max protrusion 28.1 mm
      - {type: capsule, a: [-0.0003, -0.0131, -0.0043], b: [0.0807, -0.0006, -0.012], radius: 0.0373}
  - link: right_wrist_roll_link  # collision: 1 mesh
    coarse: {type: capsule, a: [0.0008, 0.0006, 0.0003], b: [0.0388, 0.0003, 0.0003], radius: 0.0319}  # volume 1.93 x geometry, max protrusion 30.9 mm
    fine:  # 1 primitive: volume 1.93 x geometry, max protrusion 30.9 mm
      - {type: capsule, a: [0.0008, 0.0006, 0.0003], b: [0.0388, 0.0003, 0.0003], radius: 0.0319}
  - link: right_wrist_pitch_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0004, 0.0005, -0.0007], b: [0.049, 0.0006, 0.0001], radius: 0.0353}  # volume 1.54 x geometry, max protrusion 12.2 mm
    fine:  # 1 primitive: volume 1.54 x geometry, max protrusion 12.2 mm
      - {type: capsule, a: [-0.0004, 0.0005, -0.0007], b: [0.049, 0.0006, 0.0001], radius: 0.0353}
  - link: right_wrist_yaw_link  # collision: 1 mesh
    coarse: {type: capsule, a: [-0.0006, 0.0001, 0.0002], b: [0.0356, -0.0008, -0.0003], radius: 0.0318}  # volume 1.84 x geometry, max protrusion 25.6 mm
    fine:  # 1 primitive: volume 1.84 x geometry, max protrusion 25.6 mm
      - {type: capsule, a: [-0.0006, 0.0001, 0.0002], b: [0.0356, -0.0008, -0.0003], radius: 0.0318}
  - link: right_rubber_hand  # visual: 1 mesh
    coarse: {type: capsule, a: [0.0363, 0.0005, 0.017], b: [0.1053, 0.0215, 0.0081], radius: 0.0572}  # volume 3.93 x geometry, max protrusion 42 mm; WARNING: the coarse primitive is 3.9 x the geometry volume (> 3): the coarse layer refines this link often; check its geometry
    fine:  # 2 primitives: volume 2.19 x geometry (Monte Carlo), max protrusion 26.6 mm
      - {type: capsule, a: [0.0452, 0.0018, 0.0494], b: [0.1214, 0.0281, 0.0364], radius: 0.0238}
      - {type: capsule, a: [0.0342, 0.0006, 0.0006], b: [0.1128, 0.0235, -0.0065], radius: 0.0406}

# Pairs never checked.
# Adjacent (the tree path between them passes through no other segment; the loader excludes them
# anyway): [pelvis, left_hip_pitch_link] [pelvis, pelvis_contour_link] [pelvis, right_hip_pitch_link]
# [pelvis, waist_yaw_link] [left_hip_pitch_link, left_hip_roll_link]
# [left_hip_roll_link, left_hip_yaw_link] [left_hip_yaw_link, left_knee_link]
# [left_knee_link, left_ankle_pitch_link] [left_ankle_pitch_link, left_ankle_roll_link]
# [right_hip_pitch_link, right_hip_roll_link] [right_hip_roll_link, right_hip_yaw_link]
# [right_hip_yaw_link, right_knee_link] [right_knee_link, right_ankle_pitch_link]
# [right_ankle_pitch_link, right_ankle_roll_link] [waist_yaw_link, waist_roll_link]
# [waist_roll_link, torso_link] [torso_link, head_link] [torso_link, left_shoulder_pitch_link]
# [torso_link, logo_link] [torso_link, right_shoulder_pitch_link]
# [left_shoulder_pitch_link, left_shoulder_roll_link]
# [left_shoulder_roll_link, left_shoulder_yaw_link] [left_shoulder_yaw_link, left_elbow_link]
# [left_elbow_link, left_wrist_roll_link] [left_wrist_roll_link, left_wrist_pitch_link]
# [left_wrist_pitch_link, left_wrist_yaw_link] [left_wrist_yaw_link, left_rubber_hand]
# [right_shoulder_pitch_link, right_shoulder_roll_link]
# [right_shoulder_roll_link, right_shoulder_yaw_link] [right_shoulder_yaw_link, right_elbow_link]
# [right_elbow_link, right_wrist_roll_link] [right_wrist_roll_link, right_wrist_pitch_link]
# [right_wrist_pitch_link, right_wrist_yaw_link] [right_wrist_yaw_link, right_rubber_hand]
# Listed below, each with the rule that excludes it:
# - rigid: no DOF changes their relative pose (every joint between them is fixed): their distance
#   is a constant of the design that the avoidance could not change;
# - neighbours: every joint between them is in one joint group, revolute joints one after the
#   other whose axes pass within 50 mm of one point (a 2- or 3-axis joint; links on fixed
#   joints are one body): they meet at that joint by construction, like adjacent links, whichever
#   parts of the joint carry geometry (the comment gives the nearest they come);
# - inseparable: the largest distance of their fine models over the DOFs on the tree path between
#   them is below the yellow zone (50 mm): no motion takes them out of it (in contact throughout
#   where it is 0 or less).
# Separation search of 506 pairs: a grid over the limits of up to 4 path DOFs, 2000 random samples
# (seed 1) of the path DOFs of the 418 pairs with more, each refined by a coordinate ascent.
exclusions:
  - [pelvis, left_hip_roll_link]  # neighbours: one joint group between them (left_hip_pitch_joint, left_hip_roll_joint; axes within 21.6 mm of one point; nearest -36.9 mm)
  - [pelvis, left_hip_yaw_link]  # neighbours: one joint group between them (left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint; axes within 21.6 mm of one point; nearest -17.4 mm)
  - [pelvis, right_hip_roll_link]  # neighbours: one joint group between them (right_hip_pitch_joint, right_hip_roll_joint; axes within 21.6 mm of one point; nearest -5.5 mm)
  - [pelvis, right_hip_yaw_link]  # neighbours: one joint group between them (right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint; axes within 21.6 mm of one point; nearest -12.8 mm)
  - [pelvis, waist_roll_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint; axes within 2 mm of one point; nearest 10 mm)
  - [pelvis, torso_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest -15.9 mm)
  - [pelvis, head_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 247.4 mm)
  - [pelvis, logo_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 192.8 mm)
  - [left_hip_pitch_link, left_hip_yaw_link]  # neighbours: one joint group between them (left_hip_roll_joint, left_hip_yaw_joint; axes within 21.6 mm of one point; nearest 20.9 mm)
  - [left_hip_pitch_link, pelvis_contour_link]  # neighbours: one joint group between them (left_hip_pitch_joint; axes within 21.6 mm of one point; nearest -33.6 mm)
  - [left_hip_roll_link, pelvis_contour_link]  # neighbours: one joint group between them (left_hip_pitch_joint, left_hip_roll_joint; axes within 21.6 mm of one point; nearest -32.6 mm)
  - [left_hip_yaw_link, pelvis_contour_link]  # neighbours: one joint group between them (left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint; axes within 21.6 mm of one point; nearest -15 mm)
  - [left_knee_link, left_ankle_roll_link]  # neighbours: one joint group between them (left_ankle_pitch_joint, left_ankle_roll_joint; axes within 8.8 mm of one point; nearest 41.5 mm)
  - [pelvis_contour_link, right_hip_pitch_link]  # neighbours: one joint group between them (right_hip_pitch_joint; axes within 21.6 mm of one point; nearest -39.1 mm)
  - [pelvis_contour_link, right_hip_roll_link]  # neighbours: one joint group between them (right_hip_pitch_joint, right_hip_roll_joint; axes within 21.6 mm of one point; nearest -10.3 mm)
  - [pelvis_contour_link, right_hip_yaw_link]  # neighbours: one joint group between them (right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint; axes within 21.6 mm of one point; nearest -14 mm)
  - [pelvis_contour_link, waist_yaw_link]  # neighbours: one joint group between them (waist_yaw_joint; axes within 2 mm of one point; nearest -37.6 mm)
  - [pelvis_contour_link, waist_roll_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint; axes within 2 mm of one point; nearest 10.8 mm)
  - [pelvis_contour_link, torso_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest -16.4 mm)
  - [pelvis_contour_link, head_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 250.4 mm)
  - [pelvis_contour_link, logo_link]  # neighbours: one joint group between them (waist_yaw_joint, waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 196.1 mm)
  - [right_hip_pitch_link, right_hip_yaw_link]  # neighbours: one joint group between them (right_hip_roll_joint, right_hip_yaw_joint; axes within 21.6 mm of one point; nearest 14.9 mm)
  - [right_knee_link, right_ankle_roll_link]  # neighbours: one joint group between them (right_ankle_pitch_joint, right_ankle_roll_joint; axes within 8.8 mm of one point; nearest 41 mm)
  - [waist_yaw_link, torso_link]  # neighbours: one joint group between them (waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest -43.5 mm)
  - [waist_yaw_link, head_link]  # neighbours: one joint group between them (waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 220 mm)
  - [waist_yaw_link, logo_link]  # neighbours: one joint group between them (waist_roll_joint, waist_pitch_joint; axes within 2 mm of one point; nearest 163.7 mm)
  - [waist_roll_link, head_link]  # neighbours: one joint group between them (waist_pitch_joint; axes within 2 mm of one point; nearest 234 mm)
  - [waist_roll_link, logo_link]  # neighbours: one joint group between them (waist_pitch_joint; axes within 2 mm of one point; nearest 180.1 mm)
  - [torso_link, left_shoulder_roll_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 7.6 mm of one point; nearest -80.7 mm)
  - [torso_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -121.3 mm)
  - [torso_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 7.6 mm of one point; nearest 3 mm)
  - [torso_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -13.4 mm)
  - [head_link, left_shoulder_pitch_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint; axes within 7.6 mm of one point; nearest 12.8 mm)
  - [head_link, left_shoulder_roll_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 7.6 mm of one point; nearest -5.6 mm)
  - [head_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -12.6 mm)
  - [head_link, right_shoulder_pitch_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint; axes within 7.6 mm of one point; nearest 11.5 mm)
  - [head_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 7.6 mm of one point; nearest 1.8 mm)
  - [head_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -8.1 mm)
  - [left_shoulder_pitch_link, left_shoulder_yaw_link]  # neighbours: one joint group between them (left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest 21.6 mm)
  - [left_shoulder_pitch_link, logo_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint; axes within 7.6 mm of one point; nearest 39 mm)
  - [left_shoulder_roll_link, logo_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint; axes within 7.6 mm of one point; nearest -28.5 mm)
  - [left_shoulder_yaw_link, left_wrist_roll_link]  # neighbours: one joint group between them (left_elbow_joint, left_wrist_roll_joint; axes within 5 mm of one point; nearest -3.2 mm)
  - [left_shoulder_yaw_link, logo_link]  # neighbours: one joint group between them (left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -65.2 mm)
  - [left_wrist_roll_link, left_wrist_yaw_link]  # neighbours: one joint group between them (left_wrist_pitch_joint, left_wrist_yaw_joint; axes within 23 mm of one point; nearest -17.7 mm)
  - [left_wrist_roll_link, left_rubber_hand]  # neighbours: one joint group between them (left_wrist_pitch_joint, left_wrist_yaw_joint; axes within 23 mm of one point; nearest 10.8 mm)
  - [left_wrist_pitch_link, left_rubber_hand]  # neighbours: one joint group between them (left_wrist_yaw_joint; axes within 23 mm of one point; nearest -1.6 mm)
  - [logo_link, right_shoulder_pitch_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint; axes within 7.6 mm of one point; nearest 39.2 mm)
  - [logo_link, right_shoulder_roll_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint; axes within 7.6 mm of one point; nearest 2.8 mm)
  - [logo_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest -1.3 mm)
  - [right_shoulder_pitch_link, right_shoulder_yaw_link]  # neighbours: one joint group between them (right_shoulder_roll_joint, right_shoulder_yaw_joint; axes within 7.6 mm of one point; nearest 21.8 mm)
  - [right_shoulder_yaw_link, right_wrist_roll_link]  # neighbours: one joint group between them (right_elbow_joint, right_wrist_roll_joint; axes within 5 mm of one point; nearest -2.3 mm)
  - [right_wrist_roll_link, right_wrist_yaw_link]  # neighbours: one joint group between them (right_wrist_pitch_joint, right_wrist_yaw_joint; axes within 23 mm of one point; nearest -18.1 mm)
  - [right_wrist_roll_link, right_rubber_hand]  # neighbours: one joint group between them (right_wrist_pitch_joint, right_wrist_yaw_joint; axes within 23 mm of one point; nearest 13 mm)
  - [right_wrist_pitch_link, right_rubber_hand]  # neighbours: one joint group between them (right_wrist_yaw_joint; axes within 23 mm of one point; nearest 0.2 mm)
  - [head_link, logo_link]  # rigid: overlapping by 6.9 mm in every posture (no DOF between them)
  - [left_elbow_link, left_wrist_pitch_link]  # inseparable, always in contact: overlapping by at least 14.3 mm over its 2 path DOFs (left_wrist_roll_joint, left_wrist_pitch_joint)
  - [left_elbow_link, left_wrist_yaw_link]  # inseparable: at most 34.8 mm apart over its 3 path DOFs (left_wrist_roll_joint, left_wrist_pitch_joint, left_wrist_yaw_joint)
  - [right_elbow_link, right_wrist_pitch_link]  # inseparable, always in contact: overlapping by at least 14.5 mm over its 2 path DOFs (right_wrist_roll_joint, right_wrist_pitch_joint)
  - [right_elbow_link, right_wrist_yaw_link]  # inseparable: at most 34.3 mm apart over its 3 path DOFs (right_wrist_roll_joint, right_wrist_pitch_joint, right_wrist_yaw_joint)

# Position tasks: the tips of the two longest chains from the trunk 'torso_link'.
effectors:
  - {name: left_arm, frame: left_rubber_hand, point: [0.1221, -0.028, 0.0334]}
  - {name: right_arm, frame: right_rubber_hand, point: [0.1214, 0.0281, 0.0364]}

# Rest posture (the joint center of eq. 4 outside the yellow zone): mid-range, pushed apart by the virtual-force map of eq. 9 (10 steps).
# Closest checked pair there: left_shoulder_roll_link - left_elbow_link at 0.055 m (clear of the yellow zone + 0.005 m).
rest_posture:
  walk_x: 0
  walk_y: 0
  walk_yaw: 0
  left_hip_pitch_joint: 0
  left_hip_roll_joint: 0
  left_hip_yaw_joint: 0
  left_knee_joint: 0
  left_ankle_pitch_joint: 0
  left_ankle_roll_joint: 0
  right_hip_pitch_joint: 0
  right_hip_roll_joint: 0
  right_hip_yaw_joint: 0
  right_knee_joint: 0
  right_ankle_pitch_joint: 0
  right_ankle_roll_joint: 0
  waist_yaw_joint: 0
  waist_roll_joint: 0
  waist_pitch_joint: 0
  left_shoulder_pitch_joint: -0.2094
  left_shoulder_roll_joint: 0.3317
  left_shoulder_yaw_joint: -0.0651
  left_elbow_joint: 0.0236
  left_wrist_roll_joint: 0.0015
  left_wrist_pitch_joint: -0.0255
  left_wrist_yaw_joint: 0
  right_shoulder_pitch_joint: -0.2094
  right_shoulder_roll_joint: -0.3316
  right_shoulder_yaw_joint: 0.0922
  right_elbow_joint: 0.0236
  right_wrist_roll_joint: 0
  right_wrist_pitch_joint: 0
  right_wrist_yaw_joint: 0

# The sections below are copied from package://self_collision_avoidance/config/humanoid.yaml, joint names mapped to this robot:
#   'body_roll' -> 'waist_roll_joint' (the same role: trunk revolute x)
#   'body_pitch' -> 'waist_pitch_joint' (the same role: trunk revolute y)
#   'body_yaw' -> 'waist_yaw_joint' (the same role: trunk revolute z)
#   dropped 'body_x' (not a DOF of g1_29dof_rev_1_0): motion_control.ik_weights.body_x: 10.0
#   dropped 'body_y' (not a DOF of g1_29dof_rev_1_0): motion_control.ik_weights.body_y: 10.0
#   dropped 'body_z' (not a DOF of g1_29dof_rev_1_0): motion_control.ik_weights.body_z: 10.0

input_checks:
  joint_limit_tolerance: 0.01
  max_target_distance: 5.0
  max_stamp_offset: 10.0

collision_avoidance:
  enabled: true
  red_zone_stop: true
  pairs: all
  spring_constant: 1000.0
  compliance:
    default: 2.5
    joints: {}
    locked: [walk_x, walk_y, walk_yaw]
  compliance_scale: 1.0
  step_width: 0.03
  max_displacement: 0.2
  joint_center_time_constant: 0.05
  interval_time_constant: 0.02
  recovery_tolerance: 0.002
  approach_distance: 0.02
  approach_limit: separate
  activation_band: 0.005
  marker_rate: 10.0

motion_control:
  control_rate: 1000.0
  joint_state_timeout: 0.05
  guard_timeout: 0.05
  tf_timeout: 0.05
  marker_rate: 10.0
  marker_scale: 0.05
  trajectory:
    time_constant: 0.25
    max_effector_speed: 0.5
    tracking_gain: 20.0
  joint_limit_gain: 50.0
  command_lead: 3.0
  damping: 0.05
  ik_weights:
    default: 1.0
    waist_roll_joint: 4.0
    waist_pitch_joint: 4.0
    waist_yaw_joint: 4.0
    walk_x: 4.0
    walk_y: 4.0
    walk_yaw: 20.0
  nullspace_gain: 4.0
  joint_center_weights:
    default: 1.0
    walk_x: 0.0
    walk_y: 0.0
    walk_yaw: 0.0
  joint_limit_avoidance:
    border: 0.3
    weight: 8.0
    fade_displacement: 0.02
  walking:
    enabled: true
    dofs: {x: walk_x, y: walk_y, yaw: walk_yaw}
    threshold: 0.0005
    stall_progress: 0.001
    stall_time: 0.3
    re_reach: true
    gain: 2.0
    max_speed: 0.3
    max_yaw_rate: 0.3
    stop_speed: 0.005
    stop_yaw_rate: 0.02
  commanded_joints: [walk_x, walk_y, walk_yaw, waist_yaw_joint, waist_roll_joint, waist_pitch_joint, left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_joint, left_wrist_roll_joint, left_wrist_pitch_joint, left_wrist_yaw_joint, right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_joint, right_wrist_roll_joint, right_wrist_pitch_joint, right_wrist_yaw_joint]

simulation:
  rate: 1000.0
  command_timeout: 0.1
  lockstep_grace: 0.5

self_distance:
  marker_rate: 30.0
  marker_alpha: 0.5
  arrow_diameter: 0.004
  text_height: 0.025

obstacles:
  zones: {warning: 0.100, yellow: 0.050, red: 0.003}
  timeout: 0.0
  transform_tolerance: 0.1
  max_count: 128
  cloud:
    resolution: 0.02
    timeout: 0.5
    self_filter_padding: 0.02
    max_range: 5.0

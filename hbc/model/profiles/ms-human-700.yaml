# Model profile: MS-Human-700, the paper's model. Users point to their own download.
name: ms-human-700
model:
  path_env: HBC_MS_HUMAN_700    # default path, if --model-path is not given
# MuJoCo's contact settings over the model file's (absent: as the model loads). An elliptic
# cone with impratio 100 and torsional friction at the feet: over seeds 1-20 (5 s) a planted
# heel or toe point slid a median 7.0 mm against 23.2 mm as the model loads, paired p = 6e-6,
# every trial standing, at 0.79x of the speed (docs/experiments/feet.md, "the foot contact and
# quiet standing")
contact: {cone: elliptic, impratio: 100, feet_condim: 4}
forward: [1, 0, 0]              # the body faces +x
settings:                       # this model's own defaults (a user's --config/--set wins)
  planner:
    rollout_timestep: 0.002     # its own timestep: rollouts at 4 ms mispredict and it falls within 1 s
    particles: 24               # with 12 it stood 16 of 20 seeded 5 s trials, with 24 (docs/experiments/standing.md)
    # 0.6 s + a 0.2 s terminal term, replanning every 0.12 s, λ = 3: 20 of 20 seeds stood 5 s,
    # as at the paper's 0.8 s with moving rollout arms, at 2.6x its sim s per CPU-core-second;
    # push test (seeds 1-20) 6 of 20 against its 5 of 20, and 6 of 20 with welded arms at 0.8 s
    # (3 seeds lost, 3 saved; no difference is resolved). docs/experiments/performance-and-scale.md. At λ = 0.1
    # the shorter horizon lost 2 of 20 seeds (the update there is nearly greedy).
    horizon: 0.6
    terminal_time: 0.2
    execution: 0.12
    temperature: 3.0
  cost:
    # MyoFullBody's two terms the paper does not have: the pelvis's yaw from its start facing
    # (rad) and the change in distance between the feet (m). Six 60 s trials (seeds 101-106)
    # stood with and without them; with them the largest stance was 21-36 cm against 41-90 and
    # the pelvis turned 5-10° against 26-69°, smaller on 6 of 6 (p = 0.031); the push test's
    # seeds 1-20 stood 13 of 20 against 6 (0 lost, 7 saved, McNemar p = 0.016); seeds 1-20 (5 s)
    # 20 of 20 against 20 of 20; 8-16 % less CPU (docs/experiments/long-standing.md, "MS-Human-700
    # with the heading and stance terms")
    heading: 30
    stance: 100
bodies:
  head: head_neck
  pelvis: pelvis
  feet: [calcn_r, toes_r, talus_r, calcn_l, toes_l, talus_l]
support_points:
  - {name: heel_r, site: calcn_site_r, contact_bodies: [calcn_r]}
  - {name: toe_r, site: toes_site_r, contact_bodies: [toes_r]}
  - {name: heel_l, site: calcn_site_l, contact_bodies: [calcn_l]}
  - {name: toe_l, site: toes_site_l, contact_bodies: [toes_l]}
planned_joints:
  hip_flexion_r: 0.08
  hip_flexion_l: 0.08
  hip_adduction_r: 0.04
  hip_adduction_l: 0.04
  knee_angle_r: 0.08
  knee_angle_l: 0.08
  ankle_angle_r: 0.08
  ankle_angle_l: 0.08
  subtalar_angle_r: 0.04
  subtalar_angle_l: 0.04
  L5_S1_FE: 0.05
  L5_S1_LB: 0.03
posture:
  keyframe: 0
  qpos: {}
  flat_feet:                    # turn each ankle until heel and toes are equally far from the floor
    - {ankle: ankle_angle_r, heel_body: calcn_r, toe_body: toes_r}
    - {ankle: ankle_angle_l, heel_body: calcn_l, toe_body: toes_l}
  lean: auto                    # lean about the ankles until the CoM is over the support centroid
  lean_joints: [ankle_angle_r, ankle_angle_l]
  com_offset: 0.0               # m in front of the centroid
start:
  perturbation_std: 0.02
  ground_clearance: 0.0005
muscles:
  rectus_femoris: {left: [recfem_l], right: [recfem_r]}
  gluteus_maximus: {left: [glmax1_l, glmax2_l, glmax3_l], right: [glmax1_r, glmax2_r, glmax3_r]}
  gluteus_medius: {left: [glmed1_l, glmed2_l, glmed3_l], right: [glmed1_r, glmed2_r, glmed3_r]}
  gluteus_minimus: {left: [glmin1_l, glmin2_l, glmin3_l], right: [glmin1_r, glmin2_r, glmin3_r]}
  tibialis_anterior: {left: [tibant_l], right: [tibant_r]}
  peroneus_longus: {left: [perlong_l], right: [perlong_r]}
  gastrocnemius_medialis: {left: [gasmed_l], right: [gasmed_r]}
  gastrocnemius_lateralis: {left: [gaslat140_l], right: [gaslat140_r]}
  soleus: {left: [soleus_l], right: [soleus_r]}
emg_muscles: [tibialis_anterior, peroneus_longus, gastrocnemius_medialis, gastrocnemius_lateralis, soleus]
hip_flexion: {left: hip_flexion_l, right: hip_flexion_r}
standing_measures:              # what the quiet-standing columns measure (hbc/trial/standing.py, docs/data.md)
  heels: [heel_r, heel_l]       # support points: both down, and their distance apart
  joints:                       # off the natural posture, the largest of the group's each frame
    hip_flexion: [hip_flexion_r, hip_flexion_l]
    hip_rotation: [hip_rotation_r, hip_rotation_l]
    knee: [knee_angle_r, knee_angle_l]
    lumbar: [L5_S1_FE]
contact_sites:                  # long bones: a contact takes the clinical site of the nearer end (docs/data.md)
  - {bodies: [femur_r, patella_r], from: femur_r, to: tibia_r, sites: [hip_pelvis, knee_shin]}
  - {bodies: [humerus_r], from: humerus_r, to: ulna_r, sites: [shoulder_upper_arm, elbow_forearm]}
  - {bodies: [ulna_r, radius_r], from: ulna_r, to: proximal_row_r, sites: [elbow_forearm, hand_wrist]}
  - {bodies: [femur_l, patella_l], from: femur_l, to: tibia_l, sites: [hip_pelvis, knee_shin]}
  - {bodies: [humerus_l], from: humerus_l, to: ulna_l, sites: [shoulder_upper_arm, elbow_forearm]}
  - {bodies: [ulna_l, radius_l], from: ulna_l, to: proximal_row_l, sites: [elbow_forearm, hand_wrist]}
regions:
  head: [head_neck]
  hand: ["proximal_row_?", "hand_?"]
  forearm: ["ulna_?", "radius_?"]
  upper_arm: ["humerus_?"]
  pelvis: [pelvis]
  thigh: ["femur_?", "patella_?"]
  shank: ["tibia_?"]
  foot: ["talus_?", "calcn_?", "toes_?"]
  trunk: ["thoracic*", "rib*", sternum, "lumbar*", sacrum, "Abd*", "clav*", "scap*", "humphant*"]

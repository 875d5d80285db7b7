# Model profile: everything HBC needs to know about MyoFullBody (musclemimic-models).
name: myofullbody
model:
  package: musclemimic-models   # loaded with musclemimic_models.get_xml_path(<package_model>)
  package_model: myofullbody
# MuJoCo's contact settings over the model file's (absent: as the model loads). An elliptic
# cone with impratio 100 and torsional friction at the feet: over seeds 1-20 (5 s) a planted
# heel or toe point slid a median 3.4 mm against 22.5 mm as the model loads, paired p = 2e-6,
# every trial standing, at 0.88x of the speed (docs/experiments/feet.md, "the foot contact and
# quiet standing")
contact: {cone: elliptic, impratio: 100, feet_condim: 4}
forward: [0, -1, 0]             # the body faces -y at the start
settings:                       # this model's own defaults (a user's --config/--set wins)
  planner:
    # a 0.6 s horizon whose last state is scored as if held 0.2 s more, its CoM at its capture
    # point: seeds 1-20 stood 18 of 20 (as the 0.8 s horizon of the paper's cost alone did with
    # moving-arm rollouts; 19 of 20 with welded ones), the push test's seeds 1-12 2 of 12 (as
    # both), at 2.5x the simulated seconds per CPU second of the old defaults; 0.6 s without the
    # terminal term stood 14 of 20 (docs/experiments/performance-and-scale.md, "a shorter horizon
    # with a terminal term")
    horizon: 0.6
    terminal_time: 0.2
    # λ 30x the global 0.1, above the cost gaps between the best samples (about 1-3): at 0.1
    # the update put a median weight of 1.000 on the best sample, a greedy jump. Ten 60 s
    # trials (seeds 101-110) stood 9 of 10 at λ 3 (seeds 101-120: 18 of 20), 6 of 10 at 1 and
    # 3 of 10 at 0.1; falls 0.10, 0.49 and 1.08 a minute of standing; seeds 1-20 (5 s) 20 of 20
    # at 3 and 1, 19 of 20 at 0.1; the push test's seeds 1-12 4, 3 and 4 of 12 (docs/experiments/long-standing.md,
    # "the planner's temperature" and "λ = 3 at 20 seeds")
    temperature: 3.0
  cost:
    # two terms the paper does not have: the pelvis's yaw from its start facing (rad) and the
    # change in distance between the feet (m). Ten 60 s trials (seeds 101-110) stood 3 of 10
    # with them against 0 of 10, 23 s longer [+10, +35] paired by seed, with the stance kept
    # under 43 cm where it split to 80; seeds 1-20 (5 s) 19 of 20 against 18, the push test's
    # seeds 1-12 4 of 12 against 2, at the same speed (docs/experiments/long-standing.md, "heading and stance terms")
    heading: 30
    stance: 100
bodies:
  head: head
  pelvis: pelvis
  feet: [calcn_r, toes_r, talus_r, calcn_l, toes_l, talus_l]   # may touch the ground while standing
support_points:                 # heel and toe markers; hull of those in contact = support polygon
  - {name: heel_r, site: RCAL, contact_bodies: [calcn_r]}
  - {name: toe_r, site: RTOE, contact_bodies: [toes_r]}
  - {name: mt5_r, site: RMT5, contact_bodies: [calcn_r, toes_r]}
  - {name: heel_l, site: LCAL, contact_bodies: [calcn_l]}
  - {name: toe_l, site: LTOE, contact_bodies: [toes_l]}
  - {name: mt5_l, site: LMT5, contact_bodies: [calcn_l, toes_l]}
planned_joints:                 # z: target coordinates the planner samples, with sampling spread (rad)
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
  flex_extension: 0.05
  lat_bending: 0.03
posture:                        # natural standing posture q_ref: keyframe plus overrides (rad)
  keyframe: 0
  qpos: {}
  flat_feet:                    # turn each ankle until heel and toes are equally far from the floor
    - {ankle: ankle_angle_r, heel_body: calcn_r, toe_body: toes_r}
    - {ankle: ankle_angle_l, heel_body: calcn_l, toe_body: toes_l}
  lean: auto                    # lean about the ankles until the CoM is over the support centroid
  lean_joints: [ankle_angle_r, ankle_angle_l]
  com_offset: 0.0               # m in front of the centroid
start:
  perturbation_std: 0.02        # rad, seeded noise on the planned joints of the start posture
  ground_clearance: 0.0005      # m between the lowest foot geom and the floor when placed
muscles:
  rectus_femoris: {left: [recfem_l], right: [recfem_r]}
  gluteus_maximus: {left: [glmax1_l, glmax2_l, glmax3_l], right: [glmax1_r, glmax2_r, glmax3_r]}
  gluteus_medius: {left: [glmed1_l, glmed2_l, glmed3_l], right: [glmed1_r, glmed2_r, glmed3_r]}
  gluteus_minimus: {left: [glmin1_l, glmin2_l, glmin3_l], right: [glmin1_r, glmin2_r, glmin3_r]}
  tibialis_anterior: {left: [tibant_l], right: [tibant_r]}
  peroneus_longus: {left: [perlong_l], right: [perlong_r]}
  gastrocnemius_medialis: {left: [gasmed_l], right: [gasmed_r]}
  gastrocnemius_lateralis: {left: [gaslat_l], right: [gaslat_r]}
  soleus: {left: [soleus_l], right: [soleus_r]}
emg_muscles: [tibialis_anterior, peroneus_longus, gastrocnemius_medialis, gastrocnemius_lateralis, soleus]
hip_flexion: {left: hip_flexion_l, right: hip_flexion_r}
standing_measures:              # what the quiet-standing columns measure (hbc/trial/standing.py, docs/data.md)
  heels: [heel_r, heel_l]       # support points: both down, and their distance apart
  joints:                       # off the natural posture, the largest of the group's each frame
    hip_flexion: [hip_flexion_r, hip_flexion_l]
    hip_rotation: [hip_rotation_r, hip_rotation_l]
    knee: [knee_angle_r, knee_angle_l]
    lumbar: [flex_extension]
contact_sites:                  # long bones: a contact takes the clinical site of the nearer end (docs/data.md)
  - {bodies: [femur_r, patella_r], from: femur_r, to: tibia_r, sites: [hip_pelvis, knee_shin]}
  - {bodies: [humerus_r], from: humerus_r, to: ulna_r, sites: [shoulder_upper_arm, elbow_forearm]}
  - {bodies: [ulna_r, radius_r], from: ulna_r, to: lunate_r, sites: [elbow_forearm, hand_wrist]}
  - {bodies: [femur_l, patella_l], from: femur_l, to: tibia_l, sites: [hip_pelvis, knee_shin]}
  - {bodies: [humerus_l], from: humerus_l, to: ulna_l, sites: [shoulder_upper_arm, elbow_forearm]}
  - {bodies: [ulna_l, radius_l], from: ulna_l, to: lunate_l, sites: [elbow_forearm, hand_wrist]}
regions:                        # body -> body region, first matching glob wins
  head: [head, neck, head_attach]
  hand: ["*mc_?", "*ph_?", "*thumb_?", "lunate_?", "scaphoid_?", "pisiform_?", "triquetrum_?", "capitate_?", "trapezium_?", "trapezoid_?", "hamate_?"]
  forearm: ["ulna_?", "radius_?"]
  upper_arm: ["humerus_?"]
  pelvis: [pelvis]
  thigh: ["femur_?", "patella_?"]
  shank: ["tibia_?"]
  foot: ["talus_?", "calcn_?", "toes_?"]
  trunk: ["Full Body", sacrum, "lumbar*", Abdomen, torso, thorax, cervical_spine, root, bimanual_attachment, "clav*", "scap*", "humphant*"]

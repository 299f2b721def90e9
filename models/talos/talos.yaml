# TALOS, reduced (example-robot-data): for walking, the arms, head and grippers are locked at
# the SRDF's half_sitting, leaving the legs and torso (nv = 6 + 14). The soles, 0.2 m x 0.1 m,
# are TALOS's foot plates (the URDF gives meshes only).
name: talos
urdf: talos_reduced.urdf
srdf: talos.srdf
standing: half_sitting
locked: [arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint, arm_left_5_joint,
         arm_left_6_joint, arm_left_7_joint, arm_right_1_joint, arm_right_2_joint, arm_right_3_joint,
         arm_right_4_joint, arm_right_5_joint, arm_right_6_joint, arm_right_7_joint,
         gripper_left_joint, gripper_right_joint, head_1_joint, head_2_joint]
feet:
  - {frame: left_sole_link, kind: surface, sole: [0.2, 0.1]}
  - {frame: right_sole_link, kind: surface, sole: [0.2, 0.1]}

# Unitree Go1 (example-robot-data). The foot links are the centres of their collision spheres
# (r 0.02).
name: go1
urdf: go1.urdf
srdf: go1.srdf
standing: standing
feet:
  - {frame: FL_foot, radius: 0.02}
  - {frame: FR_foot, radius: 0.02}
  - {frame: RL_foot, radius: 0.02}
  - {frame: RR_foot, radius: 0.02}

# Solo 12 (example-robot-data). The FOOT frames are the centres of the foot balls; the radius,
# 0.0175 m, is read from the foot mesh's size, as the URDF gives no primitive.
name: solo12
urdf: solo12.urdf
srdf: solo.srdf
standing: standing
feet:
  - {frame: FL_FOOT, radius: 0.0175}
  - {frame: FR_FOOT, radius: 0.0175}
  - {frame: HL_FOOT, radius: 0.0175}
  - {frame: HR_FOOT, radius: 0.0175}

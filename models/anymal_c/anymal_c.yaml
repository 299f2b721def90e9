# ANYmal C (example-robot-data). Each foot's collision sphere (r 0.03) is centred 0.0225 m
# above the FOOT frame.
name: anymal_c
urdf: anymal.urdf
srdf: anymal.srdf
standing: standing
feet:
  - {name: LF_contact, frame: LF_FOOT, offset: [0, 0, 0.0225], radius: 0.03}
  - {name: RF_contact, frame: RF_FOOT, offset: [0, 0, 0.0225], radius: 0.03}
  - {name: LH_contact, frame: LH_FOOT, offset: [0, 0, 0.0225], radius: 0.03}
  - {name: RH_contact, frame: RH_FOOT, offset: [0, 0, 0.0225], radius: 0.03}

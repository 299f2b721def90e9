# ANYmal B, our own model (models/README.md). The FOOT frames are the contact points, at the
# bottom of the foot spheres (r 0.031, centred 0.02325 above): the contact frames sit at the
# sphere centres.
name: anymal
urdf: anymal.urdf
standing: [0, 0, 0.5, 0, 0, 0, 1, -0.1, 0.7, -1.0, 0.1, 0.7, -1.0, -0.1, -0.7, 1.0, 0.1, -0.7, 1.0]
feet:
  - {name: LF_contact, frame: LF_FOOT, offset: [0, 0, 0.02325], radius: 0.031}
  - {name: RF_contact, frame: RF_FOOT, offset: [0, 0, 0.02325], radius: 0.031}
  - {name: LH_contact, frame: LH_FOOT, offset: [0, 0, 0.02325], radius: 0.031}
  - {name: RH_contact, frame: RH_FOOT, offset: [0, 0, 0.02325], radius: 0.031}

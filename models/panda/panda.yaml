# Franka Panda (example-robot-data), fixed to the world; its second finger mimics the first
# and is locked.
name: panda
urdf: panda.urdf
srdf: panda.srdf
standing: default
root: fixed

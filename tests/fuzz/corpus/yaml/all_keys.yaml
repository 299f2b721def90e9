N: 20
kmax: 3
duration: 2.5
sampling_period: 0.001
alpha: 1
verbose: true
out: runs/a
plant: mujoco
q0: [3.14, 0.1, 0, 0]

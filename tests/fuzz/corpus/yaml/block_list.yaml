q0:
  - 1
  - 2
  - 3
  - 4
out: "quoted / name; $x"

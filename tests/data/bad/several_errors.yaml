# class: several errors in one file; every one is reported
cel:
  h: 2 mm
bead:
  diameter: 1 mm
  density: heavy
contact:
  e_bead: 1.5
run:
  dt: {value: 1e-5}
  seed: -1
magnetic:
  chi: 2.98
  chi: 3

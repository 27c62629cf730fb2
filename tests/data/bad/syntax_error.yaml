# class: YAML syntax error
cell:
  h: 1.8 mm
  lx: 60 mm: 3

# class: unknown key
cell:
  lx: 60 mm
  frobnicate: 3

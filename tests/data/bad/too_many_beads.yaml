# class: more beads than fit in the cell
cell:
  lx: 10 mm
  ly: 10 mm
init:
  n: 500

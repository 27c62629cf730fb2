# class: the gap h - xi does not hold a bead (h <= a)
cell:
  h: 1 mm

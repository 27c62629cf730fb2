# class: duplicate key (yaml-cpp alone would silently keep one)
cell:
  h: 1.8 mm
  lx: 60 mm
  h: 2 mm

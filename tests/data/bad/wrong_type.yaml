# class: wrong type (a list where a length is expected)
cell:
  lx: 60 mm
  ly: [60, mm]

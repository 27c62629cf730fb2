# class: wrong dimension (a field where a length is expected)
cell:
  h: 1.8 G

# class: two forms of the field at once
field:
  b: 300 G
  ramp: {rate: 30 G/s, to: 300 G}

# class: time step too long for the bead-bead contact
run:
  dt: 5e-5 s

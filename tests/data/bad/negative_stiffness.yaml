# class: negative stiffness
contact:
  k_n: -200 N/m

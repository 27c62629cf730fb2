# class: absurd bead count (would not fit in memory)
init:
  n: 100000000000000

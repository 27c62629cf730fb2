# class: field points not increasing in t
field:
  points:
    - [0 s, 0 G]
    - [10 s, 300 G]
    - [5 s, 100 G]

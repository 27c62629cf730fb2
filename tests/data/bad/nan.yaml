# class: NaN
contact:
  mu: .nan

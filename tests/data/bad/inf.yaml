# class: Inf
run:
  duration: .inf

# class: wrong type (a word where a number is expected)
run:
  duration: twenty

# class: misspelt key, with a did-you-mean suggestion
bead:
  diamter: 1 mm

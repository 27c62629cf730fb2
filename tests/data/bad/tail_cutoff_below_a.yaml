# the mean-field tail (magnetic.tail: mean_field, the default) needs a cutoff of a bead diameter at least
magnetic:
  cutoff: 0.5 mm

# magnetic.near_every must divide magnetic.far_every (near blocks tile the far block)
magnetic:
  far_every: 20
  near_every: 3

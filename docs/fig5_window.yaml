# A view for `magbeads render --scene`: the paper's 30 mm x 30 mm snapshot window (Fig. 5)
# centred in the 60 mm x 60 mm main-case cell, top view coloured by height.
output:
  views:
    - {name: fig5, view: top, width: 720, height: 720, crop: [15 mm, 15 mm, 45 mm, 45 mm], png: true, mp4: false, scalebar: true}

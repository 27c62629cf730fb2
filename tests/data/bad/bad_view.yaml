# class: views: odd width for mp4, unknown colouring, crop of the wrong length
output:
  views:
    - name: top
      width: 801
      color_by: heigth
    - name: side
      view: side
      crop: [0, 0, 10 mm]

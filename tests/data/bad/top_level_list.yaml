# class: top level is not a map
- cell
- bead

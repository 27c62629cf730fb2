# class: init.kind = file with a file that does not exist
init:
  kind: file
  file: does_not_exist.xyz

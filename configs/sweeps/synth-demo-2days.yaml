# The demo preset (../synth/demo.yaml: 3 ceiling views, 4 frames a day) with
# two recording days, day1 and day2: the groups the example sweep's
# leave-one-group-out folds hold out in turn.
include: ../synth/demo.yaml
timeline:
  groups: 2             # day1, day2

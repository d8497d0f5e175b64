classes:
  red: {[88< 1 255], v© , u: [80]}

policy:
  chunk: 16
  width: 64
  chunk: 8

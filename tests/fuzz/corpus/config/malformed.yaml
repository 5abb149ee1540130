policy:
  chunk: 16
  cameras: [front, wrist
  width: 64

base: base.yaml
policy:
  cameras: [wrist]
  encoder:
    depth: 2
  dropout: 0.1

--8<--
# A scale-like base: one policy block with a list, a nested map and scalars.
seed: 7
policy:
  name: pi0
  chunk: 50
  cameras: [front, left, right]
  image_size: [224, 224]
  encoder:
    width: 64
    depth: 4

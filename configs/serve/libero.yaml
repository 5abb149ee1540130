# openpi's LIBERO client (examples/libero/main.py): flat keys with "/" in their names.
#   {"observation/image": uint8 [224,224,3], "observation/wrist_image": ..., "observation/state": [8],
#    "prompt": str}
# Tactile forces have no LIBERO name; this map adds one: "observation/tactile" [n_taxels,3] float32.
# Images of another size than the policy's are resized with padding (openpi's resize_with_pad).
format: vtla-key-map
keys:
  observation/image: images/base
  observation/wrist_image: images/wrist
  observation/state: state
  observation/tactile: tactile/gripper
  prompt: prompt
resize_images: pad

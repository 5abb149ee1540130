# openpi's ALOHA client (examples/aloha_real, aloha_sim): nested images in channel-first uint8
#   {"images": {"cam_high": [3,224,224], "cam_left_wrist": ..., "cam_right_wrist": ..., "cam_low": ...},
#    "state": [14], "prompt": str}
# Nested maps are addressed by their path joined with "/" (images/cam_high). The two cameras a
# policy here has are taken from cam_high and cam_left_wrist; the others are accepted and dropped.
# Tactile forces go under "tactile": {"gripper": [n_taxels,3] float32}.
format: vtla-key-map
keys:
  images/cam_high: images/base
  images/cam_left_wrist: images/wrist
  state: state
  tactile/gripper: tactile/gripper
  prompt: prompt
ignore: [images/cam_right_wrist, images/cam_low]
resize_images: pad

# The pi0 family on the UR5 + 16-joint four-finger hand with 11 tactile pads: 25-D actions.
policy:
  observation: {preset: hand_observation}
  encoders:
    - {preset: cameras}
    - {preset: prompt}
  fusion: {preset: backbone}
  action_head: {preset: flow_expert_hand}
  end_effector:
    type: end_effector.dexterous_hand
    urdf: ../../robots/ur5_hand.urdf
    state: eef

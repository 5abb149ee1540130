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
    # The tasks' decoding (configs/tasks/*.yaml): a rollout executes the policy's decoded commands,
    # so `vtla rollout` refuses a policy whose relative_to or workspace differs from the task's.
    relative_to: chunk_start
    workspace_min: [0.1, -0.5, 0.02]
    workspace_max: [0.8, 0.5, 0.6]
# How the family trains: the scale's pi0 recipe (docs/training.md).
train: {preset: train_pi0}

# The pi0 family on the UR5 + two-finger tactile gripper: cameras + prompt through the Gemma-style
# prefix transformer, the flow-matching action expert, 10-D actions. Variants add a tactile block
# to `policy.encoders` (lists replace, so each variant lists its encoders).
policy:
  observation: {preset: gripper_observation}
  encoders:
    - {preset: cameras}
    - {preset: prompt}
  fusion: {preset: backbone}
  action_head: {preset: flow_expert}
  end_effector:
    type: end_effector.parallel_gripper
    urdf: ../../robots/ur5_gripper.urdf
    state: eef
    # The tasks' decoding (configs/tasks/*.yaml): a rollout executes the policy's decoded commands,
    # so `vtla rollout` refuses a policy whose relative_to or workspace differs from the task's.
    relative_to: chunk_start
    workspace_min: [0.1, -0.5, 0.02]
    workspace_max: [0.8, 0.5, 0.6]
# How the family trains: the scale's pi0 recipe (docs/training.md).
train: {preset: train_pi0}

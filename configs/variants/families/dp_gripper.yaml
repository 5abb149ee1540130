# The Diffusion Policy family (the paper's VA/VTA baselines) on the UR5 + two-finger gripper:
# ResNet-18 per camera + the state, concatenated into a global condition, ConditionalUnet1D
# diffusion head (DDPM training, DDIM sampling). No language.
policy:
  observation: {preset: dp_observation}
  encoders:
    - {preset: dp_cameras}
    - {preset: dp_state}
  fusion: {preset: dp_fusion}
  action_head: {preset: dp_head}
  end_effector:
    type: end_effector.parallel_gripper
    urdf: ../../robots/ur5_gripper.urdf
    state: eef
    # The tasks' decoding (configs/tasks/*.yaml): a rollout executes the policy's decoded commands,
    # so `vtla rollout` refuses a policy whose relative_to or workspace differs from the task's.
    relative_to: chunk_start
    workspace_min: [0.1, -0.5, 0.02]
    workspace_max: [0.8, 0.5, 0.6]
# How the family trains: the scale's Diffusion Policy recipe (docs/training.md).
train: {preset: train_dp}

# Simulator infrastructure (built with VTLA_WITH_SIM): scene loading and its errors, taxel sensing
# from contacts (resting weight, sliding shear, the kernel's conservation), the geometric pressure
# model's shapes (line, patch, disk, edge, bumps), headless EGL rendering.
# MuJoCo is linked directly only to exercise its error/warning hooks.
vtla_add_test(test_sim SOURCES test_scene.cpp test_taxels.cpp test_taxel_pressure.cpp test_render.cpp test_mesh.cpp test_scene_builder.cpp
  LINK vtla::vtla mujoco::mujoco)

# action_head.diffusion (see README.md): Diffusion Policy's ConditionalUnet1D, DDPM/DDIM.
vtla_add_plugin(diffusion SOURCES diffusion_head.cpp unet1d.cpp noise_schedule.cpp LINK vtla::nn)

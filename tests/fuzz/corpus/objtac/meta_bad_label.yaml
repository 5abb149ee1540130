name: ceramic mug
material: cheese
roughness: smooth
hardness: rigid
description: a white ceramic mug with a handle

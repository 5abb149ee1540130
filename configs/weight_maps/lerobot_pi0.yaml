# EXAMPLE weight map: a lerobot PI0Policy checkpoint (model.safetensors). Its module tree sits
# under `model.`; the normalisation buffers are skipped because the SDK's Policy keeps its
# statistics separately. The action-head/backbone plugins that land later will add renames here
# for their own names; today this only strips the prefix. Syntax: docs/weights.md.
description: lerobot pi0 policy -> SDK names (example)
skip:
  - '^(normalize_inputs|normalize_targets|unnormalize_outputs)\.'
strip_prefix: [model.]
require_all: true

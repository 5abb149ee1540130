# The project's own names, as `vtla act --example-obs` lists them: images/base, images/wrist,
# tactile/<group>, state, prompt, flat ("images/base") or nested ({"images": {"base": ...}}).
# Images must have the policy's size.
format: vtla-key-map
passthrough: true
keys: {}

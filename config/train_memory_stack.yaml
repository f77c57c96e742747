# The stacked-state SAC pilot's training (config/grids/pilot_memory_stack.yaml): config/train.yaml's, the thesis's
# method, on the last memory.frames states side by side. Only what differs from config/train.yaml.
memory:
  kind: stack             # frames 4: config/train.yaml's

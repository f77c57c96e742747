# The recurrent SAC pilot's training (config/grids/pilot_memory_gru.yaml): config/train.yaml's, the thesis's
# method, with a GRU of memory.units in the actor and the critics. Only what differs from config/train.yaml.
batch_size: 16            # sequences, each of memory.burn_in + memory.length steps (24): 384 steps a batch, against
                          # the memoryless 128 transitions; README: about 12-25 updates/s here at this size
memory:
  kind: gru               # units 64, length 16, burn_in 8: config/train.yaml's, R2D2's proportions

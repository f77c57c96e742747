# The pilot nets_256: config/train_guided.yaml (the shipped grid's training) with the thesis code's network and
# batch sizes, 256 x 256 and 256, in place of config/train.yaml's 128 x 128 and 128. A file of what it changes
# over config/train.yaml (train.launch config:=).
steps: 150000
hidden: [256, 256]
batch_size: 256
env:
  initial_action: rest

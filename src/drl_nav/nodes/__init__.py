"""The nodes, each parameters -> objects -> loop: train (train.launch), evaluate (evaluate.launch), validate
(validate.launch) and fixed_episodes (the thesis code's test_velodyne_<algorithm>.py). No module imports one;
the scripts start each through entry.run, which imports it by name inside a Ctrl-C guard."""

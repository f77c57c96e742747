"""What every layer shares and nothing ROS needs: the names of things, file writing, the typed
configuration loader, run directories, geometry."""

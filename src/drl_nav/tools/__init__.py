"""The tools behind `rosrun drl_nav <tool>`: bench, demo, demo_drive, screenshot, teleop_key."""

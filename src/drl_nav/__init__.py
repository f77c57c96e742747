"""drl_nav: deep reinforcement learning navigation on a simulated Pioneer 3-DX."""

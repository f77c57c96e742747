"""The thesis's own figures, which the reports set beside ours."""
# Thesis Tables 4.2 and 4.3: successful episodes of 64, one run each. Table 4.2 prints DDPG-Sparse
# as "53/6"; its 82.81 % is 53/64.
THESIS = {
    "sparse": {"SAC-Dense": 64, "SAC-Slam": 63, "SAC-Sparse": 63, "TD3-Slam": 63, "TD3-Sparse": 63,
               "TD3-Dense": 58, "DDPG-Dense": 55, "DDPG-Slam": 22, "DDPG-Sparse": 53},
    "cluttered": {"SAC-Dense": 56, "SAC-Slam": 48, "SAC-Sparse": 55, "TD3-Slam": 46, "TD3-Sparse": 40,
                  "TD3-Dense": 30, "DDPG-Dense": 10, "DDPG-Slam": 29, "DDPG-Sparse": 50},
}

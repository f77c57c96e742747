# The moving obstacles at the end of a control period (sim_node's /obstacles): those active this episode.
Header header                    # frame_id: the world frame
MovingObstacle[] obstacles

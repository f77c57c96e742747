"""Keyboard teleoperation: the key-to-velocity logic, free of ROS and terminals."""

# key: (linear step, angular step); ' ' and 's' stop.
KEYS = {"w": (0.1, 0.0), "x": (-0.1, 0.0), "a": (0.0, 0.2), "d": (0.0, -0.2)}
HELP = "w/x: faster/slower   a/d: turn left/right   s or space: stop   q: quit"


class Teleop:
    def __init__(self, max_linear=1.0, max_angular=1.5707963):
        self.max_linear, self.max_angular = max_linear, max_angular
        self.linear = self.angular = 0.0

    def press(self, key):
        """Updates the command for one key; returns False on quit."""
        if key == "q":
            self.linear = self.angular = 0.0
            return False
        if key in (" ", "s"):
            self.linear = self.angular = 0.0
        elif key in KEYS:
            dv, dw = KEYS[key]
            self.linear = min(max(self.linear + dv, 0.0), self.max_linear)
            self.angular = min(max(self.angular + dw, -self.max_angular), self.max_angular)
        return True

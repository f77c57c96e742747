"""The rviz screenshot renders, headless, a picture of an evaluation bag."""
import subprocess

import numpy as np
from test_evaluate_bag import write_bag


def test_screenshot_of_a_bag(tmp_path):
    write_bag(tmp_path / "eval.bag")
    png = tmp_path / "shot.png"
    p = subprocess.run(["rosrun", "drl_nav", "screenshot", str(tmp_path / "eval.bag"), "--out", str(png),
                        "--seconds", "8"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    import matplotlib.image

    img = matplotlib.image.imread(str(png))
    assert img.shape[0] >= 800 and img.shape[1] >= 1000
    # Not a blank window: rviz drew the panels, the grid and the trajectories.
    assert len(np.unique(img.reshape(-1, img.shape[-1])[:, :3], axis=0)) > 20

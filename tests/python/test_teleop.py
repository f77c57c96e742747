from drl_nav.tools.teleop import Teleop


def test_keys_step_and_clamp_the_command():
    t = Teleop(max_linear=0.25, max_angular=0.3)
    for _ in range(5):
        t.press("w")
    assert t.linear == 0.25
    t.press("a")
    t.press("a")
    assert t.angular == 0.3
    t.press("x")
    assert abs(t.linear - 0.15) < 1e-12
    for _ in range(5):
        t.press("x")
    assert t.linear == 0.0  # the P3-DX does not reverse in this stack (v in [0, 1])
    t.press("d")
    assert abs(t.angular - 0.1) < 1e-12
    t.press(" ")
    assert (t.linear, t.angular) == (0.0, 0.0)
    assert t.press("q") is False

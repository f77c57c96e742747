"""The classical baseline on hand-made grids, without ROS: the potential goes
through doors and keeps off walls, DWA drives a unicycle through a door to the
goal without coming closer than its footprint, the path guide points a policy
at the door, and bad parameters are named."""
import math

import numpy as np
import pytest

from drl_nav.planning import potential
from drl_nav.rl.actions import from_velocity, to_velocity
from drl_nav.planning.baseline import ClassicalPlanner
from drl_nav.planning.core import LazyDijkstra, descend, distance_transform, grid_dijkstra
from drl_nav.planning.costmap import CostMap, body_clearance
from drl_nav.planning.guide import PathGuide
from drl_nav.planning.params import PlannerParams
from drl_nav.planning.potential import Potential

RES = 0.05


def room(door=(6.5, 7.5), extra=()):
    """10 x 10 m walled room, origin at its corner; a wall along y = 5 with one door in x."""
    occ = np.zeros((200, 200), np.int8)

    def box(x0, y0, x1, y1):
        occ[int(round(y0 / RES)):int(round(y1 / RES)), int(round(x0 / RES)):int(round(x1 / RES))] = 100

    for b in [(0, 0, 10, 0.1), (0, 9.9, 10, 10), (0, 0, 0.1, 10), (9.9, 0, 10, 10),
              (0, 4.9, door[0], 5.1), (door[1], 4.9, 10, 5.1), *extra]:
        box(*b)
    return occ


def drive(planner, occ, start, goal, steps=300, origin=(0.0, 0.0)):
    """Integrates the commanded unicycle at 100 Hz; returns final pose, steps, least chassis clearance."""
    pose = np.array(start, float)
    planner.reset(goal)
    truth = CostMap(occ, RES, origin, planner.params)
    v = w = 0.0
    least = math.inf
    for k in range(1, steps + 1):
        v, w = planner.command(tuple(pose), v, w, occ, RES, origin)
        assert 0.0 <= v <= planner.params.max_linear + 1e-9 and abs(w) <= planner.params.max_angular + 1e-9
        for _ in range(10):
            pose += [0.01 * v * math.cos(pose[2]), 0.01 * v * math.sin(pose[2]), 0.01 * w]
        least = min(least, float(body_clearance(truth, planner.params, pose[:1], pose[1:2], pose[2:])[0]))
        if math.hypot(pose[0] - goal[0], pose[1] - goal[1]) < 0.3:
            return pose, k, least
    return pose, steps, least


def test_potential_goes_through_the_door_and_keeps_off_walls():
    params = PlannerParams()
    cm = CostMap(room(), RES, (0.0, 0.0), params)
    pot = Potential(cm, goal=(2.0, 8.0), robot=(2.0, 2.0))
    start = float(pot.at(np.array([2.0]), np.array([2.0]))[0])
    via_door = math.hypot(7.0 - 2.0, 5.0 - 2.0) + math.hypot(7.0 - 2.0, 8.0 - 2.0)
    assert via_door <= start <= 1.4 * via_door  # never the 6 m straight through the wall
    assert math.isinf(pot.at(np.array([4.0]), np.array([5.0 + params.lethal_radius - 0.1]))[0])
    assert math.isinf(pot.at(np.array([0.2]), np.array([2.0]))[0])  # within lethal_radius of the west wall
    assert pot.at(np.array([2.0]), np.array([8.0]))[0] < 0.2


def test_a_closed_wall_leaves_the_robot_unreachable_and_it_heads_for_the_goal_directly():
    cm = CostMap(room(door=(6.5, 6.5)), RES, (0.0, 0.0), PlannerParams())
    pot = Potential(cm, goal=(2.0, 8.0), robot=(2.0, 2.0))
    assert not pot.reachable_from_robot
    planner = ClassicalPlanner()
    planner.reset((2.0, 8.0))
    v, w = planner.command((2.0, 2.0, math.pi / 2), 0.0, 0.0, room(door=(6.5, 6.5)), RES, (0.0, 0.0))
    assert v > 0 and abs(w) < 0.7  # facing the goal, it drives toward it until the wall stops it


def test_dwa_drives_through_the_door_to_the_goal():
    planner = ClassicalPlanner()
    occ = room(extra=[(3.0, 2.5, 3.6, 3.1)])
    pose, steps, least = drive(planner, occ, (2.0, 2.0, 0.0), (2.0, 8.0))
    assert math.hypot(pose[0] - 2.0, pose[1] - 8.0) < 0.3, pose
    assert steps < 250
    assert least >= planner.params.footprint_radius - 0.03
    assert planner.stuck_steps == 0


def test_a_goal_outside_the_mapped_area_is_planned_to_through_unknown_space():
    # Only the south half is mapped; the goal lies 4 m north of the grid's edge.
    occ = room()[:100]
    planner = ClassicalPlanner()
    pose, steps, least = drive(planner, occ, (5.0, 2.0, 0.0), (5.0, 8.5))
    assert math.hypot(pose[0] - 5.0, pose[1] - 8.5) < 0.3 and least > planner.params.footprint_radius - 0.03


def test_the_goal_is_reached_rather_than_overshot():
    planner = ClassicalPlanner()
    pose, steps, _ = drive(planner, room(), (3.0, 2.0, 0.0), (3.6, 2.0), steps=50)
    assert math.hypot(pose[0] - 3.6, pose[1] - 2.0) < 0.3 and steps < 20


def test_a_goal_behind_the_stopped_robot_is_turned_to_and_reached():
    # Stopped 0.6 m from the goal, which lies behind it: every sample of a turn in place ties on
    # position, and only the final heading tells them apart.
    planner = ClassicalPlanner()
    pose, steps, _ = drive(planner, room(), (3.0, 2.0, 0.0), (2.4, 2.0), steps=60)
    assert math.hypot(pose[0] - 2.4, pose[1] - 2.0) < 0.3 and steps < 40


def test_a_robot_already_too_close_to_a_wall_backs_out_instead_of_freezing():
    planner = ClassicalPlanner()
    pose, steps, _ = drive(planner, room(), (2.0, 4.62, math.pi / 2), (2.0, 2.0), steps=100)
    assert math.hypot(pose[0] - 2.0, pose[1] - 2.0) < 0.3


def test_out_of_a_pocket_whose_back_wall_faces_the_goal():
    occ = room(door=(8.5, 9.5), extra=[(3.0, 2.0, 3.1, 4.0), (4.9, 2.0, 5.0, 4.0), (3.0, 4.0, 5.0, 4.1)])
    planner = ClassicalPlanner()
    pose, steps, least = drive(planner, occ, (4.0, 3.3, math.pi / 2), (4.0, 7.0), steps=400)
    assert math.hypot(pose[0] - 4.0, pose[1] - 7.0) < 0.3 and least > planner.params.footprint_radius - 0.03


def test_standing_still_for_stall_steps_turns_the_robot_onto_the_plan(monkeypatch):
    planner = ClassicalPlanner()
    planner.reset((2.0, 8.0))
    occ, pose = room(), (7.0, 3.0, 0.0)  # the plan leaves north-west, through the door at x = 7
    monkeypatch.setattr(planner.dwa, "choose", lambda *a: (0.0, 0.0, True))  # DWA's local minimum
    turns = [planner.command(pose, 0.0, 0.0, occ, RES, (0.0, 0.0)) for _ in range(planner.params.stall_steps + 1)]
    assert all(t == (0.0, 0.0) for t in turns[:-1]) and planner.recoveries == 1
    v, w = planner.command(pose, 0.0, 0.0, occ, RES, (0.0, 0.0))
    assert v == 0.0 and w > 0.5  # turning left, toward the door to the north
    pose = (7.0, 3.0, math.pi / 2)
    assert planner.command(pose, 0.0, 0.0, occ, RES, (0.0, 0.0)) == (0.0, 0.0)  # facing it: DWA again


def test_parameters_are_validated_by_name(caplog):
    assert PlannerParams.from_dict({"horizon": 2}).horizon == 2.0
    with caplog.at_level("WARNING"):  # warned about and ignored, as the C++ ParamReader does
        assert PlannerParams.from_dict({"horizn": 2}, "base.yaml") == PlannerParams()
    assert "base.yaml: unknown field 'horizn' ignored" in caplog.text
    with pytest.raises(ValueError, match="linear_accel must be positive"):
        PlannerParams.from_dict({"linear_accel": -1})
    with pytest.raises(ValueError, match="max_linear must be a number"):
        PlannerParams.from_dict({"max_linear": "fast"})
    with pytest.raises(ValueError, match="footprint's circles"):
        PlannerParams.from_dict({"chassis_width": 0.8})


def test_the_shipped_config_holds_the_defaults():
    import os

    import yaml

    path = os.path.join(os.path.dirname(__file__), "..", "..", "config", "baseline.yaml")
    from dataclasses import asdict

    shipped = asdict(PlannerParams.from_dict(yaml.safe_load(open(path)), path))
    assert shipped == pytest.approx(asdict(PlannerParams()), rel=1e-7)


def test_from_velocity_inverts_to_velocity():
    for v, w in [(0.0, 0.0), (1.0, math.pi / 2), (0.37, -0.8)]:
        back = to_velocity(from_velocity(v, w))
        assert back == pytest.approx((v, w), abs=1e-6)


def test_the_path_guide_points_at_the_door_when_the_goal_is_behind_the_wall():
    guide = PathGuide()
    guide.reset((2.0, 8.0))
    distance, bearing = guide.guide((2.0, 2.0, 0.0), lambda: (room(), RES, (0.0, 0.0)))
    # At least the taut string past the west jamb (6.5, 5) at lethal_radius; at most the way through
    # the door's middle on the 8-connected plan.
    past_jamb = 2 * math.hypot(6.5 + guide.params.lethal_radius - 2.0, 3.0)
    assert past_jamb <= distance <= 1.1 * 2 * math.hypot(7.0 - 2.0, 3.0)
    # The goal is straight up (+90 deg) through the wall; the door's west jamb is at +34 deg.
    assert math.radians(25) < bearing < math.radians(34)
    assert guide.plans == 1


def test_the_path_guide_leaves_a_goal_in_sight_alone_and_a_goal_without_a_plan_too():
    guide = PathGuide()
    guide.reset((8.0, 3.0))
    assert guide.guide((2.0, 1.0, 1.0), lambda: (np.zeros((200, 200), np.int8), RES, (0.0, 0.0))) is None
    guide.reset((2.0, 8.0))  # through the door, the goal is in sight again
    assert guide.guide((7.0, 6.0, 0.0), lambda: (room(), RES, (0.0, 0.0))) is None
    guide.reset((2.0, 8.0))  # behind a wall without a door there is no plan
    assert guide.guide((2.0, 2.0, 0.0), lambda: (room(door=(6.5, 6.5)), RES, (0.0, 0.0))) is None


def test_the_guided_relative_goal_turns_the_heading_by_the_corner_and_keeps_it_in_sight():
    guide = PathGuide()
    pose = (2.0, 2.0, math.pi / 2)  # facing the goal straight ahead, through the wall
    guide.begin(pose, 6.0, 0.0)
    assert guide.goal == pytest.approx((2.0, 8.0))
    distance, heading = guide.relative_goal(pose, 6.0, 0.0, lambda: (room(), RES, (0.0, 0.0)))
    # The corner (east, +25..34 deg) lies 55..65 deg to the right of the goal's bearing.
    assert math.radians(-65) < heading < math.radians(-55) and distance > 11.0
    open_room = np.zeros((200, 200), np.int8)
    guide.begin(pose, 6.0, 0.1)  # a new episode plans anew, here on an empty map
    assert guide.relative_goal(pose, 6.0, 0.1, lambda: (open_room, RES, (0.0, 0.0))) == (6.0, 0.1)


def scipy_potential(free, cost, res, goal_cell):
    """The potential as scipy's Dijkstra gave it before the C++ core: the runs trained until then planned so."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    rows, cols = free.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    src, dst, weight = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        a = (slice(0, rows - dr), slice(max(0, -dc), cols - max(0, dc)))
        b = (slice(dr, rows), slice(max(0, dc), cols + min(0, dc)))
        both = free[a] & free[b]
        src.append(index[a][both])
        dst.append(index[b][both])
        weight.append(res * math.hypot(dr, dc) * (1.0 + 0.5 * (cost[a][both] + cost[b][both])))
    graph = coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))),
                       shape=(rows * cols, rows * cols)).tocsr()
    return dijkstra(graph, directed=False, indices=index[goal_cell]).reshape(rows, cols)


def test_the_core_dijkstra_gives_scipys_potential_to_the_bit():
    """Guided runs trained before and after the core must have seen the same plans: not close, equal."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        free, cost, res, goal = random_search_grid(rng)
        assert np.array_equal(grid_dijkstra(free, cost, res, goal), scipy_potential(free, cost, res, goal))


def random_search_grid(rng):
    rows, cols = (int(n) for n in rng.integers(1, 50, 2))
    free = rng.random((rows, cols)) < rng.uniform(0.3, 1.0)
    cost = rng.random((rows, cols)) * float(rng.choice([0.0, 1.0, 9.0]))
    if rng.random() < 0.5:
        cost = np.round(cost, 1)  # equal costs make equal-length paths, whose sums may round apart
    goal = (int(rng.integers(rows)), int(rng.integers(cols)))
    free[goal] |= rng.random() < 0.8
    return free, cost, float(rng.choice([0.05, 0.1, 0.3])), goal


def test_a_lazy_search_holds_the_full_searchs_values_wherever_it_has_settled():
    """The path guide's search stops early; what it has settled must be what the full one gives, to the bit,
    and every other cell must stay above it so that a descent never steps onto one."""
    rng = np.random.default_rng(11)
    for _ in range(200):
        free, cost, res, goal = random_search_grid(rng)
        full = grid_dijkstra(free, cost, res, goal)
        lazy = LazyDijkstra(free, cost, res, goal)
        for _ in range(3):
            cell = (int(rng.integers(free.shape[0])), int(rng.integers(free.shape[1])))
            lazy.settle(*cell)
            near = full <= full[cell]
            assert np.array_equal(lazy.values[near], full[near])
            assert (lazy.values[~near] > full[cell]).all()
            assert (lazy.values >= full).all()
    with pytest.raises(ValueError, match=r"cell \(5, 0\) outside the 5 x 5 grid"):
        LazyDijkstra(np.ones((5, 5), bool), np.zeros((5, 5)), 0.1, (0, 0)).settle(5, 0)


def python_descent(values, start, goal, max_steps):
    """Potential.path's steepest descent as numpy did it before the C++ core."""
    r, c = start
    if not math.isfinite(values[r, c]):
        return np.zeros((0, 2), int)
    rows, cols = values.shape
    cells = [(r, c)]
    for _ in range(max_steps):
        if (r, c) == goal:
            break
        r0, r1, c0, c1 = max(r - 1, 0), min(r + 2, rows), max(c - 1, 0), min(c + 2, cols)
        window = values[r0:r1, c0:c1]
        k = int(np.argmin(window))
        if window.flat[k] >= values[r, c]:
            break
        r, c = r0 + k // window.shape[1], c0 + k % window.shape[1]
        cells.append((r, c))
    return np.array(cells)


def test_the_core_descent_is_numpys_step_for_step():
    rng = np.random.default_rng(5)
    for _ in range(200):
        free, cost, res, goal = random_search_grid(rng)
        values = grid_dijkstra(free, cost, res, goal)
        if rng.random() < 0.3:
            values = np.round(values, 0)  # plateaus and ties: the first least neighbour wins
        start = (int(rng.integers(free.shape[0])), int(rng.integers(free.shape[1])))
        steps = int(rng.choice([1, 5, 2000]))
        assert np.array_equal(descend(values, start, goal, steps), python_descent(values, start, goal, steps))
    with pytest.raises(ValueError, match="outside the 2 x 2 grid"):
        descend(np.zeros((2, 2)), (0, 2), (0, 0), 5)


def test_the_path_guide_steers_alike_with_the_lazy_and_the_full_search():
    """The guide's answers along a drive through the room's door, lazy search against full, to the bit."""
    class FullSearchGuide(PathGuide):
        lazy_potential = False

    grid = room(extra=[(2, 2, 3, 3), (6, 7, 6.5, 8)])
    lazy, full = PathGuide(), FullSearchGuide()
    rng = np.random.default_rng(2)
    for start, goal in (((1.0, 1.0), (8.0, 8.0)), ((8.5, 2.0), (1.5, 8.5)), ((5.0, 3.0), (5.0, 4.5))):
        lazy.reset(goal)
        full.reset(goal)
        for t in np.linspace(0.0, 1.0, 40):
            # Along the straight line (into the wall, where the plans are cut off and made anew) with jitter.
            x, y = np.add(start, t * np.subtract(goal, start)) + rng.normal(0.0, 0.3, 2)
            pose = (float(x), float(y), float(rng.uniform(-math.pi, math.pi)))
            ours = lazy.guide(pose, lambda: (grid, RES, (0.0, 0.0)))
            assert ours == full.guide(pose, lambda: (grid, RES, (0.0, 0.0)))
            assert np.array_equal(lazy.potential.path(pose), full.potential.path(pose))
        assert lazy.plans == full.plans > 4


def test_the_clearance_on_a_grid_of_points_is_that_of_each_point():
    rng = np.random.default_rng(9)
    for origin in ((0.0, 0.0), (-3.27, 1.5)):
        costmap = CostMap(room(extra=[(2, 2, 3, 3)]), RES, origin, PlannerParams())
        cx = origin[0] + rng.uniform(-1.0, 11.0) + 0.1 * (np.arange(130) + 0.5)  # runs off the map's far edge
        cy = origin[1] - 2.0 + 0.1 * (np.arange(90) + 0.5)                       # starts before its near one
        X, Y = np.meshgrid(cx, cy)
        on_grid = costmap.clearance_on_grid(cx, cy)
        assert np.array_equal(on_grid, costmap.clearance(X, Y))
        assert np.isinf(on_grid).any() and np.isfinite(on_grid).any()


def test_one_points_value_is_at_s_for_any_point_lazy_or_not():
    costmap = CostMap(room(extra=[(2, 2, 3, 3)]), RES, (0.0, 0.0), PlannerParams())
    rng = np.random.default_rng(4)
    for lazy in (False, True):
        pot = Potential(costmap, (8.0, 8.0), (1.0, 1.0), lazy=lazy)
        points = rng.uniform(-4.0, 14.0, (300, 2))  # the grid spans -3..13 m: some fall off it
        for x, y in [*points, (np.nan, 5.0), (5.0, np.inf)]:
            with np.errstate(invalid="ignore"):  # numpy's cast of nan and inf to a cell index
                assert pot.value_at((x, y)) == pot.at(np.array([x]), np.array([y]))[0]


def test_a_plan_through_the_room_is_the_same_with_scipys_dijkstra(monkeypatch):
    costmap = CostMap(room(extra=[(2, 2, 3, 3), (6, 7, 6.5, 8)]), RES, (0.0, 0.0), PlannerParams())
    core = Potential(costmap, (8.0, 8.0), (1.0, 1.0))
    monkeypatch.setattr(potential, "grid_dijkstra", scipy_potential)
    reference = Potential(costmap, (8.0, 8.0), (1.0, 1.0))
    assert np.isfinite(core.values).sum() > 5000
    assert np.array_equal(core.values, reference.values)
    assert np.array_equal(core.path((1.0, 1.0)), reference.path((1.0, 1.0)))


def test_the_core_distance_transform_gives_scipys_to_the_bit():
    from scipy import ndimage

    rng = np.random.default_rng(3)
    for _ in range(200):
        rows, cols = (int(n) for n in rng.integers(1, 60, 2))
        occupied = rng.random((rows, cols)) < float(rng.choice([0.002, 0.05, 0.5, 0.95]))
        occupied[int(rng.integers(rows)), int(rng.integers(cols))] = True
        assert np.array_equal(distance_transform(occupied), ndimage.distance_transform_edt(~occupied))
    occupied = room() >= 50
    assert np.array_equal(distance_transform(occupied), ndimage.distance_transform_edt(~occupied))
    with pytest.raises(ValueError, match="occupied cell"):
        distance_transform(np.zeros((3, 3), bool))


def test_the_core_dijkstra_refuses_a_goal_off_the_grid_and_mismatched_arrays():
    free, cost = np.ones((3, 4), bool), np.zeros((3, 4))
    with pytest.raises(ValueError, match=r"goal cell \(3, 0\) outside the 3 x 4 grid"):
        grid_dijkstra(free, cost, 0.1, (3, 0))
    with pytest.raises(ValueError, match="one shape"):
        grid_dijkstra(free, np.zeros((4, 3)), 0.1, (0, 0))

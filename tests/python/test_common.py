"""The bottom layer: atomic writes, the typed configuration loader, the run directory's fallbacks for older
layouts, and the yaw/quaternion conversion."""
import dataclasses
import math
import os
from typing import List

import pytest
import yaml

from drl_nav.common import files
from drl_nav.common.config import ConfigError, choice, load, load_file, merge
from drl_nav.common.geometry import quaternion_to_yaw, wrap, yaw_to_quaternion
from drl_nav.common.rundir import RunDir, cut_short


def test_a_writer_that_fails_leaves_the_old_file_whole_and_no_temporary_file(tmp_path):
    path = tmp_path / "summary.json"
    files.write_json(str(path), {"episodes": 64})
    with pytest.raises(TypeError):
        files.write_json(str(path), {"bad": object()})  # json cannot write it: the write fails half-way
    assert yaml.safe_load(path.read_text()) == {"episodes": 64}
    assert os.listdir(tmp_path) == ["summary.json"]
    files.write_csv(str(tmp_path / "t.csv"), ["a", "b"], [{"a": 1, "b": 2, "c": 3}])
    assert files.read_csv(str(tmp_path / "t.csv")) == [{"a": "1", "b": "2"}]
    assert files.read_csv(str(tmp_path / "missing.csv")) == []


@dataclasses.dataclass
class Inner:
    mode: str = choice("fast", ("fast", "slow"))
    gain: float = 1.0


@dataclasses.dataclass
class Outer:
    width: int
    layers: List[int] = dataclasses.field(default_factory=lambda: [1])
    inner: Inner = dataclasses.field(default_factory=Inner)

    def validate(self):
        return "width must be positive" if self.width <= 0 else None


def test_the_loader_types_nests_defaults_and_names_the_file_and_the_field(tmp_path, caplog):
    cfg = load(Outer, {"width": 3, "inner": {"gain": 2}}, "a.yaml")
    assert cfg == Outer(3, [1], Inner("fast", 2.0)) and isinstance(cfg.inner.gain, float)
    for values, message in (({}, "a.yaml: width is missing"),
                            ({"width": 2.5}, "a.yaml: width must be a whole number, got 2.5"),
                            ({"width": True}, "a.yaml: width must be a whole number, got True"),
                            ({"width": 1, "layers": [1, "x"]}, r"a.yaml: layers\[1\] must be a whole number"),
                            ({"width": 1, "inner": {"mode": "warp"}}, "a.yaml: inner.mode: unknown 'warp'"),
                            ({"width": 1, "inner": 3}, "a.yaml: inner must be a section"),
                            ({"width": 0}, "a.yaml: width must be positive")):
        with pytest.raises(ConfigError, match=message):
            load(Outer, values, "a.yaml")
    with caplog.at_level("WARNING"):
        assert load(Outer, {"width": 1, "inner": {"gian": 3}}, "a.yaml") == Outer(1)
    assert "a.yaml: inner: unknown field 'gian' ignored" in caplog.text
    bad = tmp_path / "list.yaml"
    bad.write_text("- 1\n")
    with pytest.raises(ConfigError, match="list.yaml: expected a mapping"):
        load_file(Outer, str(bad))
    with pytest.raises(ConfigError, match="nothing.yaml"):
        load_file(Outer, str(tmp_path / "nothing.yaml"))
    assert merge({"a": 1, "s": {"x": 1, "y": 2}}, {"s": {"y": 3}}) == {"a": 1, "s": {"x": 1, "y": 3}}


def test_a_run_directory_falls_back_for_older_layouts(tmp_path):
    run = RunDir(tmp_path / "run")
    os.makedirs(run.path)
    # No config.yaml (a bare checkpoint's folder): no guidance, the (0, 0) start, as those runs were trained.
    assert (run.config(), run.guidance(), run.initial_action()) == ({}, "direct", "zero")
    assert run.policy() == run.path  # nothing to evaluate: the loader refuses the path by name
    for name in ("checkpoint.pt", "best.pt", "selected.pt"):
        (tmp_path / "run" / name).write_bytes(b"x")
        assert run.policy() == run.file(name)  # the pick, else the best, else the last
    assert RunDir.resolve_policy(run.path) == run.file("selected.pt")
    assert RunDir.of_policy(run.file("best.pt")).path == run.path
    run.write_config({"guidance": "path", "env": {"initial_action": "rest"}})
    assert (run.guidance(), run.initial_action()) == ("path", "rest")
    assert run.evaluation("sparse") is None and run.evaluation_shortfall("sparse") == "not evaluated on sparse"
    files.write_json(run.evaluation_path("sparse"), {"bags": [{"totals": {"episodes": 40, "goal": 30}}]})
    assert run.evaluation_shortfall("sparse") == cut_short({"episodes": 40}, "sparse") == \
        "eval_sparse.json holds 40 of the 64 episodes: an evaluation cut short"
    os.makedirs(run.file("evals"))
    for steps in (40000, 50000, 60000):
        (tmp_path / "run" / "evals" / ("%07d.pt" % steps)).write_bytes(b"x")
    (tmp_path / "run" / "evals" / "notes.pt").write_bytes(b"x")
    assert [s for s, _ in run.candidates(50000)] == [50000, 60000]


def test_what_a_kill_leaves_in_a_run_directory_is_named_once_each(tmp_path):
    run = RunDir(tmp_path / "run")
    os.makedirs(run.file("evals"))
    for name in ("checkpoint.pt", "buffer_0000100.npz", "buffer_0000120.npz", "buffer_0000140.npz.tmp.npz",
                 "checkpoint.pt.tmp", "evals/0000100.pt.tmp", "episodes.csv"):
        (tmp_path / "run" / name).write_bytes(b"x")
    keep = run.buffer_file(100)
    assert sorted(run.stale_files(keep)) == sorted(run.file(n) for n in (
        "buffer_0000120.npz", "buffer_0000140.npz.tmp.npz", "checkpoint.pt.tmp", "evals/0000100.pt.tmp"))
    assert run.old_buffers(keep) == [run.file("buffer_0000120.npz")]
    # Two buffers (a kill between the two writes): which one the checkpoint names is inside it, not said outside.
    assert run.checkpoint_steps() is None
    os.remove(run.file("buffer_0000120.npz"))
    assert run.checkpoint_steps() == 100


def test_a_run_names_the_worlds_it_was_evaluated_in(tmp_path):
    run = RunDir(tmp_path / "run")
    assert run.evaluated_worlds() == []
    os.makedirs(run.path)
    for name in ("eval_sparse.json", "eval_sparse+perturb.json", "eval_crowd.json.tmp", "eval_cluttered.bag",
                 "evals.csv"):
        (tmp_path / "run" / name).write_bytes(b"x")
    assert run.evaluated_worlds() == ["sparse", "sparse+perturb"]


def test_yaw_and_quaternion_round_trip():
    for yaw in (0.0, 1.0, -2.5, math.pi - 1e-9):
        x, y, z, w = yaw_to_quaternion(yaw)
        assert (x, y) == (0.0, 0.0) and math.isclose(z * z + w * w, 1.0)
        assert quaternion_to_yaw(z, w, x, y) == pytest.approx(yaw)
    assert wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)

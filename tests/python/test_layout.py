"""The catkin view of the package (catkin_ws/src/drl_nav) links every
top-level entry that belongs to the package, and nothing else."""
import os

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE_VIEW = os.path.join(ROOT, "catkin_ws", "src", "drl_nav")
# Repository entries that are not part of the catkin package.
# out/ and runs/ are what make demo and training write, .venv/ what make venv makes (git ignores them); results/
# (the grids and the pilots) is part of the package: evaluate.launch's default policy lies in it.
NOT_PACKAGE = {".git", ".ci", ".gitignore", "catkin_ws", "Makefile", "README.md", "docs", ".pytest_cache", "out", "runs",
               ".venv"}


def test_every_package_entry_is_linked():
    top = {e for e in os.listdir(ROOT) if e not in NOT_PACKAGE}
    linked = {e for e in os.listdir(PACKAGE_VIEW) if os.path.islink(os.path.join(PACKAGE_VIEW, e))}
    assert top == linked, "link these into catkin_ws/src/drl_nav: %s; stale links: %s" % (
        sorted(top - linked), sorted(linked - top))


def test_links_resolve_to_the_top_level():
    for e in os.listdir(PACKAGE_VIEW):
        path = os.path.join(PACKAGE_VIEW, e)
        if os.path.islink(path):
            assert os.path.realpath(path) == os.path.join(os.path.realpath(ROOT), e)


def test_every_launch_argument_is_documented():
    """roslaunch --ros-args shows each argument's doc=: the launches' one reference."""
    import xml.etree.ElementTree as ET
    launch = os.path.join(ROOT, "launch")
    missing = ["%s: %s" % (name, arg.get("name")) for name in sorted(os.listdir(launch))
               for arg in ET.parse(os.path.join(launch, name)).iter("arg")
               if arg.get("value") is None and not arg.get("doc")]
    assert not missing

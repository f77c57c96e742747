from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

# Every subpackage by name: setuptools installs only those listed.
setup(**generate_distutils_setup(
    packages=["drl_nav", "drl_nav.agents", "drl_nav.analysis", "drl_nav.common", "drl_nav.experiments",
              "drl_nav.nodes", "drl_nav.planning", "drl_nav.rl", "drl_nav.ros", "drl_nav.tools"],
    package_dir={"": "src"}))

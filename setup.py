"""Python packaging for catkin (catkin_python_setup). Not for pip: see README."""
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(
    packages=["dynamic_drive", "dynamic_drive.campaign", "dynamic_drive.control", "dynamic_drive.nodes",
              "dynamic_drive.nodes.sim", "dynamic_drive.replay", "dynamic_drive.simulation", "dynamic_drive.coverage"],
    package_dir={"": "src"},
))

"""Shared pytest setup.

Under ``source env.sh`` the package comes from the catkin workspace (whose relay merges the generated msg and
cfg modules into it). Without it, the ROS-free cores still import from src/.
"""
import os
import sys

try:
    import dynamic_drive  # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src"))

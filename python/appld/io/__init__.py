"""Interoperability with ROS: demonstrations from and to bag files.

Importing this package needs the ``rosbags`` library; ``appld.demonstration`` does not.
"""

from appld.io.bags import read_bag, write_bag

__all__ = ["read_bag", "write_bag"]

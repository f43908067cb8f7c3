"""Interoperability with ROS: demonstrations from and to bag files, and map_server's map
files (:mod:`appld.io.map_server`).

Bags need the ``bags`` extra (rosbags); it is imported on first use of ``read_bag`` or
``write_bag``, so the rosparam exporter works without it.
"""

__all__ = ["read_bag", "write_bag"]


def __getattr__(name):
    if name in __all__:
        from appld.io import bags

        return getattr(bags, name)
    raise AttributeError(f"module 'appld.io' has no attribute {name!r}")

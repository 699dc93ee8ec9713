"""parafoil_bringup: composes the node set (the nav2_bringup habit).

ROS-free ``core``: the closed loop (plant + guidance + control in one loop), Monte-Carlo campaigns,
plots and the rosbag2 MCAP writer/reader. Commands: ``land`` (fly the default mission through the
node set), ``montecarlo``, ``recorder``, ``replay``, ``report``; ``compose`` runs the node classes
in one process (integration tests); ``launch/land.launch.py`` for full ROS installs.
"""

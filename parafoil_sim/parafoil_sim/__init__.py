"""parafoil_sim: truth plant (6-DOF parafoil-payload), environment, closed loop, Monte-Carlo, ROS
nodes, MCAP recording/replay. World frame: ENU (see parafoil_guidance); the 6-DOF equations are
integrated in NED/FRD internally (flight-dynamics convention) and converted at the boundary."""

"""parafoil_sim: the truth plant (6-DOF parafoil-payload model, actuators, ISA atmosphere, Dryden
wind, navigation output) and its ROS node. World frame: ENU (see parafoil_common); the 6-DOF
equations are integrated in NED/FRD internally (flight-dynamics convention) and converted at the
boundary."""

"""`land --live` serves the flight to Foxglove: an independent WebSocket client (`websockets`, not
the SDK) speaks Foxglove's protocol to it, subscribes to the odometry channel while the canopy
flies (through a guidance crash and restart: the `restart_flight` fixture), decodes the CDR with
rosbags (not rclpy) and finds every position it received in the bag, stamp for stamp. The 3D
scene channel is advertised with its ros2msg schema."""


def test_land_live_serves_the_odometry_the_bag_records(restart_flight):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    r, run_dir, client = restart_flight
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert client.error is None, client.error
    odom_ch = client.channels["/parafoil/odom"]
    assert (odom_ch["encoding"], odom_ch["schemaName"], odom_ch["schemaEncoding"]) == \
        ("cdr", "nav_msgs/msg/Odometry", "ros2msg")
    scene = client.channels.get("/parafoil/scene")
    assert scene is not None and scene["schemaName"] == "visualization_msgs/msg/MarkerArray"

    store = get_typestore(Stores.ROS2_JAZZY)
    live = {}
    for _, _, payload in client.messages:
        m = store.deserialize_cdr(payload, "nav_msgs/msg/Odometry")
        p = m.pose.pose.position
        live[(m.header.stamp.sec, m.header.stamp.nanosec)] = (p.x, p.y, p.z)
    bag = {}
    with AnyReader([run_dir / "bag"], default_typestore=store) as reader:
        conns = [c for c in reader.connections if c.topic == "/parafoil/odom"]
        for conn, _, raw in reader.messages(connections=conns):
            m = reader.deserialize(raw, conn.msgtype)
            p = m.pose.pose.position
            bag[(m.header.stamp.sec, m.header.stamp.nanosec)] = (p.x, p.y, p.z)
    # the live node was up before the first step (the sim waits for it): it saw the whole flight
    assert len(live) >= 0.95 * len(bag) > 1000, (len(live), len(bag))
    assert set(live) <= set(bag)
    for stamp, pos in live.items():
        assert pos == bag[stamp], stamp      # the same CDR bytes, decoded: equal to the bit
    assert (run_dir / "live.log").stat().st_size > 0

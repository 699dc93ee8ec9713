"""`land --live` serves the flight to Foxglove: an independent WebSocket client (`websockets`, not
the SDK) speaks Foxglove's protocol to it, subscribes to the odometry channel while the canopy
flies, decodes the CDR with rosbags (not rclpy) and finds every position it received in the bag,
stamp for stamp. The 3D scene channel is advertised with its ros2msg schema."""
import json
import os
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROS2 = os.path.join(ROOT, "tools", "bin", "ros2")
pytestmark = pytest.mark.skipif(not os.environ.get("AMENT_PREFIX_PATH"), reason="needs `source env.sh`")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FoxgloveClient(threading.Thread):
    """Connects (retrying while the server comes up), subscribes to the topics wanted as they are
    advertised, and keeps (topic, log time, payload) of every message until the server goes."""

    def __init__(self, url, topics):
        super().__init__(daemon=True)
        self.url, self.topics = url, set(topics)
        self.channels, self.messages, self.error = {}, [], None

    def run(self):
        from websockets.exceptions import ConnectionClosed
        from websockets.sync.client import connect
        deadline = time.monotonic() + 60.0
        while True:
            try:
                ws = connect(self.url, subprotocols=["foxglove.sdk.v1"], open_timeout=2.0)
                break
            except (OSError, TimeoutError) as e:
                if time.monotonic() > deadline:
                    self.error = f"no server at {self.url}: {e}"
                    return
                time.sleep(0.1)
        subs = {}
        with ws:
            try:
                while True:
                    frame = ws.recv(timeout=30.0)
                    if isinstance(frame, str):
                        msg = json.loads(frame)
                        if msg.get("op") == "advertise":
                            new = []
                            for ch in msg["channels"]:
                                self.channels[ch["topic"]] = ch
                                if ch["topic"] in self.topics:
                                    subs[len(subs) + 1] = ch["topic"]
                                    new.append({"id": len(subs), "channelId": ch["id"]})
                            if new:
                                ws.send(json.dumps({"op": "subscribe", "subscriptions": new}))
                    elif frame[0] == 0x01:   # message data: opcode, subscription id, log time, payload
                        sub_id, log_time = struct.unpack_from("<IQ", frame, 1)
                        self.messages.append((subs[sub_id], log_time, bytes(frame[13:])))
            except (ConnectionClosed, TimeoutError):
                return


def test_land_live_serves_the_odometry_the_bag_records(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore
    port = _free_port()
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", ["/parafoil/odom"])
    client.start()
    r = subprocess.run([sys.executable, ROS2, "run", "parafoil_bringup", "land", "--live", "--live-port", str(port),
                        "--runs-dir", str(tmp_path)], capture_output=True, text=True, timeout=240)
    client.join(timeout=40.0)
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
    run_dir = next(d for d in tmp_path.iterdir() if d.is_dir())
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
    assert Path(run_dir / "live.log").exists()

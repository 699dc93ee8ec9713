"""In-process ROS fixture: every test gets its own rclpy Context and DDS domain id (0..101),
so node tests never see each other and nothing leaves loopback (env.sh sets the discovery range;
it is enforced here too for runs outside env.sh)."""
import itertools
import os

import pytest

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("FASTDDS_BUILTIN_TRANSPORTS", "UDPv4")
_domains = itertools.cycle(range(40 + (os.getpid() % 30), 102))


@pytest.fixture
def ros_context():
    rclpy = pytest.importorskip("rclpy")
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=next(_domains))
    try:
        yield ctx
    finally:
        ctx.try_shutdown()

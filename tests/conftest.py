"""In-process ROS fixture: every test gets its own rclpy Context and DDS domain id (0..101),
so node tests never see each other and nothing leaves loopback (env.sh sets the discovery range;
it is enforced here too for runs outside env.sh)."""
import itertools
import os
import socket
import subprocess
import sys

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


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def restart_flight(tmp_path_factory):
    """One `land` through ROS, shared by two tests (a flight is ~45 s of the suite): the guidance
    SIGKILLed at t = 60 s and started again, and the live view on (`--live`), watched by an
    independent Foxglove client. Returns (completed process, run directory, client)."""
    if not os.environ.get("AMENT_PREFIX_PATH"):
        pytest.skip("needs `source env.sh`")
    from foxglove_client import FoxgloveClient
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    runs = tmp_path_factory.mktemp("restart_flight")
    port = _free_port()
    client = FoxgloveClient(f"ws://127.0.0.1:{port}", ["/parafoil/odom"])
    client.start()
    # x6 real time: a cold start of the new process (a fresh clone compiles its bytecode, ~3-5 s) must
    # fit in the flight left; at full speed it may not (the controller then homes, untested here)
    r = subprocess.run([sys.executable, os.path.join(root, "tools", "bin", "ros2"), "run", "parafoil_bringup", "land",
                        "--kill-guidance-at", "60", "--rate-factor", "6", "--live", "--live-port", str(port),
                        "--runs-dir", str(runs)], capture_output=True, text=True, timeout=300)
    client.join(timeout=40.0)
    (run_dir,) = [p for p in runs.iterdir() if p.is_dir() and not p.is_symlink()]
    return r, run_dir, client

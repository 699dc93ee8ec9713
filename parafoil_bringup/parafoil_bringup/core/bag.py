"""rosbag2-compatible MCAP bags without rosbag2 (ROS-free: mcap + the installed .msg files).

Layout (rosbag2 Jazzy, the MCAP storage plugin): a directory with ``metadata.yaml`` (version 9) and
``<name>_0.mcap``; MCAP profile ``ros2``; one schema per type named ``pkg/msg/Type`` with
encoding ``ros2msg`` and the full definition text (root .msg, then each dependency once after a
line of 80 '=' and ``MSG: pkg/Type``); channels with ``cdr`` messages and metadata
``offered_qos_profiles`` (YAML) and ``topic_type_hash`` (RIHS01); log time = receive time.
Chunks are small and written as they fill, so a killed writer loses at most one chunk; a stopped
one (``close``) writes the summary, footer and the final metadata.yaml.
"""
import os
import struct
import threading

import yaml
from parafoil_common.msg_definitions import message_definition, type_hash


class BagError(RuntimeError):
    """A bag that cannot be read (missing, truncated, corrupt)."""


def qos_dicts(profiles):
    """rosbag2 v9 offered_qos_profiles entries from rclpy QoSProfile-like objects."""
    out = []
    for q in profiles:
        def dur(d):
            ns = d.nanoseconds if hasattr(d, "nanoseconds") else 0
            if ns <= 0 or ns >= 2 ** 63 - 1:
                return {"sec": 9223372036, "nsec": 854775807}
            return {"sec": ns // 10 ** 9, "nsec": ns % 10 ** 9}
        out.append({"history": q.history.name.lower(), "depth": int(q.depth),
                    "reliability": q.reliability.name.lower(), "durability": q.durability.name.lower(),
                    "deadline": dur(q.deadline), "lifespan": dur(q.lifespan),
                    "liveliness": q.liveliness.name.lower(),
                    "liveliness_lease_duration": dur(q.liveliness_lease_duration),
                    "avoid_ros_namespace_conventions": bool(q.avoid_ros_namespace_conventions)})
    return out


class BagWriter:
    """Thread-safe rosbag2 MCAP writer. add_topic(), write() then close() (idempotent)."""

    def __init__(self, bag_dir, chunk_size=256 * 1024):
        from mcap.writer import CompressionType, Writer
        if os.path.exists(bag_dir) and os.listdir(bag_dir):
            raise BagError(f"bag directory {bag_dir} exists and is not empty")
        os.makedirs(bag_dir, exist_ok=True)
        self.dir = bag_dir
        self.name = os.path.basename(os.path.normpath(bag_dir))
        self.file = f"{self.name}_0.mcap"
        self._f = open(os.path.join(bag_dir, self.file), "wb")
        self._w = Writer(self._f, chunk_size=chunk_size, compression=CompressionType.NONE)
        self._w.start(profile="ros2", library="parafoil_bringup recorder (mcap-python)")
        self._lock = threading.Lock()
        self.topics = {}       # name -> dict(type, channel, count, qos)
        self._schemas = {}
        self.t_min = self.t_max = None
        self.closed = False
        self._write_metadata()

    def add_topic(self, topic, type_name, qos=()):
        with self._lock:
            if topic in self.topics or self.closed:
                return
            if type_name not in self._schemas:
                self._schemas[type_name] = self._w.register_schema(
                    name=type_name, encoding="ros2msg", data=message_definition(type_name).encode())
            q = qos_dicts(qos)
            ch = self._w.register_channel(topic=topic, message_encoding="cdr", schema_id=self._schemas[type_name],
                                          metadata={"offered_qos_profiles": yaml.safe_dump(q, sort_keys=False),
                                                    "topic_type_hash": type_hash(type_name)})
            self.topics[topic] = {"type": type_name, "channel": ch, "count": 0, "qos": q}

    def write(self, topic, data, log_time_ns, publish_time_ns=None):
        with self._lock:
            if self.closed:
                return
            t = self.topics[topic]
            self._w.add_message(t["channel"], log_time=int(log_time_ns), data=bytes(data),
                                publish_time=int(publish_time_ns if publish_time_ns is not None else log_time_ns),
                                sequence=t["count"])
            t["count"] += 1
            self.t_min = log_time_ns if self.t_min is None else min(self.t_min, log_time_ns)
            self.t_max = log_time_ns if self.t_max is None else max(self.t_max, log_time_ns)

    @property
    def message_count(self):
        return sum(t["count"] for t in self.topics.values())

    def _write_metadata(self):
        start = self.t_min or 0
        dur = (self.t_max - self.t_min) if self.t_min is not None else 0
        info = {"rosbag2_bagfile_information": {
            "version": 9, "storage_identifier": "mcap", "relative_file_paths": [self.file],
            "duration": {"nanoseconds": int(dur)}, "starting_time": {"nanoseconds_since_epoch": int(start)},
            "message_count": self.message_count,
            "topics_with_message_count": [
                {"topic_metadata": {"name": k, "type": v["type"], "serialization_format": "cdr",
                                    "offered_qos_profiles": v["qos"], "type_description_hash": type_hash(v["type"])},
                 "message_count": v["count"]} for k, v in self.topics.items()],
            "compression_format": "", "compression_mode": "",
            "files": [{"path": self.file, "starting_time": {"nanoseconds_since_epoch": int(start)},
                       "duration": {"nanoseconds": int(dur)}, "message_count": self.message_count}],
            "custom_data": None, "ros_distro": "jazzy"}}
        tmp = os.path.join(self.dir, "metadata.yaml.tmp")
        with open(tmp, "w") as f:
            yaml.safe_dump(info, f, sort_keys=False)
        os.replace(tmp, os.path.join(self.dir, "metadata.yaml"))

    def close(self):
        with self._lock:
            if self.closed:
                return
            self.closed = True
            self._w.finish()
            self._f.close()
            self._write_metadata()


def read_bag(bag_dir):
    """All messages of a bag: list of (topic, type_name, log_time_ns, cdr bytes), in file order.

    Raises BagError with a one-line reason for a missing, truncated or corrupt bag."""
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    from mcap.stream_reader import StreamReader
    if os.path.isdir(bag_dir):
        files = sorted(f for f in os.listdir(bag_dir) if f.endswith(".mcap"))
        if not files:
            raise BagError(f"{bag_dir}: no .mcap file in the bag directory")
        path = os.path.join(bag_dir, files[0])
    elif os.path.isfile(bag_dir):
        path = bag_dir
    else:
        raise BagError(f"{bag_dir}: no such bag")
    out = []
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            header = reader.get_header()
            if header.profile != "ros2":
                raise BagError(f"{path}: MCAP profile {header.profile!r}, expected 'ros2'")
            for schema, channel, msg in reader.iter_messages(log_time_order=False):
                out.append((channel.topic, schema.name if schema else "", msg.log_time, msg.data))
        return out
    except BagError:
        raise
    except (McapError, ValueError, EOFError, OSError, KeyError, IndexError, struct.error) as e:
        # (struct.error: a file shorter than the 8-byte magic; found by the fuzz suite)
        # count what a sequential read still gets, to make the message useful
        n = 0
        try:
            with open(path, "rb") as f:
                for rec in StreamReader(f, skip_magic=False).records:
                    n += type(rec).__name__ == "Message"
        except Exception:
            pass
        raise BagError(f"{path}: truncated or corrupt MCAP ({type(e).__name__}: {e}); {n} messages readable "
                       "before the damage") from None

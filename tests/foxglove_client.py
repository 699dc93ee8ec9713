"""An independent client of Foxglove's WebSocket protocol (`websockets`, not the SDK), for the
live-view tests."""
import json
import struct
import threading
import time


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

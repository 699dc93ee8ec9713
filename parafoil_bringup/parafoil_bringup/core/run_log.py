"""Campaign results that survive a crash: one JSON line per finished run (``runs.jsonl``).

Each line is written, flushed and fsynced as soon as its run finishes, so a killed campaign loses
at most the runs in flight. A line cut short by a kill is ignored with a warning on reading and
cut off before anything is appended after it. Every line carries the key of its campaign (a hash
of the loaded campaign and the guidance), so ``--resume`` skips exactly the runs already done for
that campaign.
"""
import hashlib
import json
import os

RUNS_FILE = "runs.jsonl"
CAMPAIGN_FILE = "campaign.json"


def campaign_key(cfg: dict, guidance: str) -> str:
    """Identity of a campaign's runs: the loaded campaign (defaults + file + overrides) and the guidance."""
    text = json.dumps({"campaign": cfg, "guidance": guidance}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def read_runs(path):
    """(records, warnings) of a runs.jsonl; a missing file has none, unreadable lines are skipped."""
    records, warnings = [], []
    if not os.path.exists(path):
        return records, warnings
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        last = i == len(lines) - 1            # no newline after it: the writer was cut off
        try:
            rec = json.loads(line)
            if not isinstance(rec, dict) or last:
                raise ValueError("incomplete")
            records.append(rec)
        except ValueError:
            what = "truncated last line" if last else f"unreadable line {i + 1}"
            warnings.append(f"{path}: {what} ignored ({len(line)} bytes)")
    return records, warnings


class RunLog:
    """Append-only runs.jsonl (fsynced per line)."""

    def __init__(self, path, resume=False):
        self.path = path
        if resume:
            self._cut_partial_line()
        elif os.path.exists(path):
            os.replace(path, path + ".previous")
        self._f = open(path, "a")

    def _cut_partial_line(self):
        if not os.path.exists(self.path):
            return
        with open(self.path, "rb+") as f:
            data = f.read()
            end = data.rfind(b"\n") + 1
            if end != len(data):
                f.truncate(end)

    def append(self, record: dict):
        self._f.write(json.dumps(record) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self):
        self._f.close()

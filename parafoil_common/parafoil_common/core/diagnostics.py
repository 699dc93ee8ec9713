"""The key/value schema of the node set's diagnostic_msgs/DiagnosticArray messages.

A DiagnosticStatus carries strings only. Each status name below has a fixed set of keys, each
with one type, encoded so that the value comes back exactly: floats as their shortest round-trip
repr, bools as true/false, lists of floats comma-separated. Senders refuse keys outside the
schema; readers (report, the control node's lockstep) get typed values back.

| status name          | from     | keys |
|----------------------|----------|------|
| parafoil/guidance    | guidance | one per navigation sample: the lockstep acknowledgement (stamp = the sample) |
| parafoil/control     | control  | controller mode and identified turn gain, 1 Hz and on every mode change |
| parafoil/touchdown   | sim      | the landing result (latched) |
"""
import math

FLOAT_LIST = "float_list"

SCHEMAS = {
    "parafoil/guidance": {
        "instance": str, "plans": int, "new_plan": bool, "processing_ms": float, "iterations": int,
        "solve_time_ms": float, "iteration_times_ms": FLOAT_LIST, "cost": float, "terminal_miss_m": float,
        "terminal_heading_error_rad": float, "converged": bool, "status": str, "last_error": str,
        "reachable_miss_lower_bound_m": float, "reach_margin": float, "final_approach_released": bool,
        "authority_recovered": bool,
        "starts": int, "keep_out_zones": int, "keep_out_intrusion_m": float,
        "output": str, "phase": str, "heading_cmd_rad": float, "nav_mode": str, "nav_outliers": int,
    },
    "parafoil/control": {
        "left": float, "right": float, "turn_rate_cmd_rps": float, "turn_gain_identified": float, "cmd_mode": str,
        "rejected_stamps": int, "nav_mode": str, "nav_outliers": int, "nav_dead_reckoned": int,
        "turn_bias_identified_rps": float, "brake_jam": str,
    },
    "parafoil/touchdown": {
        "t_s": float, "x_m": float, "y_m": float, "miss_m": float, "heading_error_deg": float,
        "touchdown_vertical_mps": float, "touchdown_horizontal_mps": float, "touchdown_along_m": float,
        "touchdown_across_m": float, "held_steps": int, "nav_dropped": int, "seed": int,
        "flight_wall_s": float, "sim_cpu_s": float,   # first step to touchdown; the sim process CPU
    },
}


def _encode_value(kind, v):
    if kind is bool:
        return "true" if v else "false"
    if kind is float:
        return repr(float(v))
    if kind is int:
        return str(int(v))
    if kind == FLOAT_LIST:
        return ",".join(repr(float(x)) for x in v)
    return str(v)


def _decode_value(kind, s):
    if kind is bool:
        return s == "true"
    if kind is float:
        return float(s)
    if kind is int:
        return int(s)
    if kind == FLOAT_LIST:
        return [float(x) for x in s.split(",")] if s else []
    return s


def encode(name, values: dict):
    """[(key, string)] for a status of the schema; a key outside it is a programming error."""
    schema = SCHEMAS[name]
    unknown = set(values) - set(schema)
    if unknown:
        raise KeyError(f"{name}: keys {sorted(unknown)} are not in the diagnostics schema")
    return [(k, _encode_value(schema[k], v)) for k, v in values.items()]


def decode(name, pairs):
    """Typed values of a status; unknown keys (a newer sender) stay strings, unreadable values are skipped."""
    schema = SCHEMAS.get(name, {})
    out = {}
    for k, s in pairs:
        kind = schema.get(k, str)
        try:
            out[k] = _decode_value(kind, s)
        except ValueError:
            continue
        if kind is float and not math.isfinite(out[k]) and s.lower() not in ("nan", "inf", "-inf"):
            del out[k]
    return out

"""`ros2 run parafoil_guidance plan --problem P.json [--out S.json]` (also `python -m`).

Plans one trajectory with the SCP guidance and writes the solution JSON (layout: Plan.to_dict).
Invalid input is a one-line error on stderr and exit code 2.
"""
import argparse
import json
import math
import sys

from .core import GuidanceProblem, ProblemError, ScpGuidance


def _finite_json(obj):
    """JSON has no NaN: non-finite floats (e.g. heading error without a target heading) -> null."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite_json(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite_json(v) for v in obj]
    return obj


def main(argv=None):
    ap = argparse.ArgumentParser(prog="plan", description=__doc__.splitlines()[0])
    ap.add_argument("--problem", required=True, help="problem JSON (ENU m, rad, heading CCW from east)")
    ap.add_argument("--out", help="solution JSON (default: stdout)")
    args = ap.parse_args(argv)
    try:
        with open(args.problem) as f:
            raw = json.load(f)
        problem = GuidanceProblem.from_dict(raw)
    except FileNotFoundError:
        print(f"plan: error: problem file not found: {args.problem}", file=sys.stderr)
        return 2
    except json.JSONDecodeError as e:
        print(f"plan: error: {args.problem} is not valid JSON: {e}", file=sys.stderr)
        return 2
    except ProblemError as e:
        print(f"plan: error: invalid problem: {e}", file=sys.stderr)
        return 2
    plan = ScpGuidance().solve(problem)
    text = json.dumps(_finite_json(plan.to_dict()), indent=1)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")
    else:
        print(text)
    print(f"plan: {plan.status} after {plan.iterations} iterations ({plan.starts} starts) in "
          f"{plan.solve_time_s * 1e3:.1f} ms, miss {plan.terminal_miss_m:.2f} m, heading error "
          f"{math.degrees(plan.terminal_heading_error_rad):.2f} deg", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

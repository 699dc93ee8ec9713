"""Energy-aware initial guesses for the SCP: heading histories that already spend the path length
the altitude gives.

The air mass carries the vehicle by the integrated wind W whatever it does (the wind depends on
altitude, and altitude on time only), so in the air frame the task is exact: fly the path length
L = integral v(z(t)) dt, with the turn-rate bound, so that the air displacement equals
r = target - start - W. The excess L - |r| is the energy to burn. A guess that ignores it (fly
straight at the target) leaves the SCP at a stationary point when the start is symmetric
(released overhead, or lined up on final with height to spare): turning left and turning right
look equally useless to the linearization, so it never turns.

Each family below steers node by node in the air frame: it burns the excess in its own pattern
while the excess lasts, then homes on the start of a final leg along the landing heading (two
turn radii long) and on the target. The guesses are cheap (pure floats, ~0.1 ms for 40 nodes)
and only need to land in the right basin: the SCP makes them exact.
"""
import math

import numpy as np

# (pattern, turn sign): direct homing; one or more loops at the full turn rate (a spiral down when the
# excess is large); S-turns about the bearing. Signs: +1 left (CCW), -1 right.
FAMILIES = (("direct", 0.0), ("loop", 1.0), ("loop", -1.0), ("s_turns", 1.0), ("s_turns", -1.0))

FINAL_LEG_TURN_RADII = 2.0            # straight final before the target, in turn radii: room to line up
S_TURN_OFFSET_RAD = math.pi / 3.0     # S-turns weave +-60 deg about the bearing: half the path is progress


def air_displacement_required(disc):
    """r: the displacement through the air that ends the flight on the target (ENU m)."""
    return disc.target - (disc.x0 + disc.W.sum(axis=0))


def excess_path_m(disc):
    """Path length the descent gives minus the air distance to the target: > 0, height to burn;
    < 0, no trajectory reaches the target (minus it is the reachable-set miss bound)."""
    return float(disc.vq_w.sum()) - float(np.hypot(*air_displacement_required(disc)))


def guess_headings(disc, psi0, psi_f, pattern, sign):
    """Node headings of one family (unwrapped, turn-rate feasible: each step's change within
    0.999 [lo_dpsi, hi_dpsi]). psi_f: landing heading or None."""
    two_pi, pi = 2.0 * math.pi, math.pi
    rx, ry = air_displacement_required(disc).tolist()
    step = disc.vq_w.sum(axis=1)
    remaining = np.cumsum(step[::-1])[::-1].tolist()      # path from node k to the end
    step = step.tolist()
    his, los = (0.999 * disc.hi_dpsi).tolist(), (0.999 * disc.lo_dpsi).tolist()
    rate = float(disc.max_dpsi[0] / disc.dt[0])
    radius = float(disc.v[0]) / rate                       # turn radius at the full rate
    leg = FINAL_LEG_TURN_RADII * radius if psi_f is not None else 0.0
    ax, ay = (rx - leg * math.cos(psi_f), ry - leg * math.sin(psi_f)) if psi_f is not None else (rx, ry)
    px = py = 0.0
    psi = float(psi0)
    out = [psi]
    captured = psi_f is None            # past the start of the final leg: home on the target itself
    side = sign or 1.0
    burning = pattern != "direct"
    for k in range(len(step)):
        if not captured and math.hypot(ax - px, ay - py) < radius:
            captured = True
        tx, ty = (rx, ry) if captured else (ax, ay)
        dist = math.hypot(tx - px, ty - py)
        bearing = math.atan2(ty - py, tx - px)
        turn = (bearing - psi + pi) % two_pi - pi
        # path still needed: the turn onto the bearing (arc minus its chord's progress), the way
        # there and the final leg
        need = dist + (0.0 if captured else leg) + radius * (abs(turn) - math.sin(abs(turn)))
        if burning and remaining[k] - need > 0.0 and not captured:
            if pattern == "loop":
                d = his[k] if sign > 0 else los[k]
            else:
                want = (bearing + side * S_TURN_OFFSET_RAD - psi + pi) % two_pi - pi
                if los[k] < want < his[k]:
                    side = -side            # reached this side's heading: weave back
                d = max(los[k], min(his[k], want))
        else:
            burning = False                 # once homing, stay homing
            d = max(los[k], min(his[k], turn))
        mid = psi + 0.5 * d
        half = 0.5 * d
        chord = step[k] * (math.sin(half) / half if abs(half) > 1e-9 else 1.0)
        px += chord * math.cos(mid)
        py += chord * math.sin(mid)
        psi += d
        out.append(psi)
    return np.array(out)

#!/usr/bin/env python3
"""Matches every lane of MetaDrive 0.2.5's road network (its geometry dump) with one of ours.

For each MetaDrive lane, the best of our lanes is the one whose centre line is closest to the
MetaDrive centre line's samples (every metre, in MetaDrive's frame; ours from `copo_replay
--geometry`, computed from the exact straight or arc). A lane is matched when that distance is
within --center-tol, the widths within --width-tol, the headings agree and the line types are
the same kind. Spawn slots are matched by position. Prints one JSON object; --check exits 1 when
anything is unmatched.

  geometry_check.py --copo-replay build/sim/replay/copo_replay --scene intersection \
      --metadrive tests/data/metadrive/geometry/intersection.json.gz [--check] [--details]
"""
import argparse
import gzip
import json
import math
import subprocess
import sys


def load_json(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return json.load(f)


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def distance_to_lane(lane, x, y, heading):
    """Distance (m) from (x, y) to our lane's centre line within its extent, with the heading
    difference (rad) there; inf beyond the ends."""
    if lane["type"] == "straight":
        (ax, ay), (bx, by) = lane["start"], lane["end"]
        dx, dy = bx - ax, by - ay
        L = math.hypot(dx, dy)
        ux, uy = dx / L, dy / L
        s = (x - ax) * ux + (y - ay) * uy
        if s < -0.05 or s > L + 0.05:  # the ends, to the centre tolerance
            return math.inf, math.inf
        d = abs(-(x - ax) * uy + (y - ay) * ux)
        return d, abs(wrap(heading - math.atan2(uy, ux)))
    cx, cy = lane["center"]
    r = lane["radius"]
    d = abs(math.hypot(x - cx, y - cy) - r)
    phi = math.atan2(y - cy, x - cx)
    # Within the arc: the closest centre-line sample of ours is within a metre along it.
    best = math.inf
    best_h = math.inf
    for s, px, py, ph in lane["centerline"]:
        dd = math.hypot(x - px, y - py)
        if dd < best:
            best, best_h = dd, abs(wrap(heading - ph))
    if best > 1.0:
        return math.inf, math.inf
    # Heading of the arc at the projection (the tangent at phi, either sense).
    t1 = wrap(phi + math.pi / 2)
    t2 = wrap(phi - math.pi / 2)
    dh = min(abs(wrap(heading - t1)), abs(wrap(heading - t2)))
    return d, dh if best_h < math.pi / 2 else best_h


def line_kind(t):
    """MetaDrive's and our line types in common terms."""
    return {"continuous": "continuous", "side": "side", "continuous_white": "continuous",
            "continuous_yellow": "continuous", "broken": "broken", "none": "none"}.get(t, t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--copo-replay", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--metadrive", required=True, help="MetaDrive's geometry dump (.json[.gz])")
    ap.add_argument("--center-tol", type=float, default=0.05)
    ap.add_argument("--width-tol", type=float, default=0.01)
    ap.add_argument("--slot-tol", type=float, default=0.05)
    ap.add_argument("--check", action="store_true", help="exit 1 unless everything matches")
    ap.add_argument("--details", action="store_true", help="list every lane's match")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scene setting for our network, e.g. road_network_version=1 (repeatable)")
    a = ap.parse_args()

    md = load_json(a.metadrive)
    args = [a.copo_replay, "--scene", a.scene, "--geometry"]
    for kv in a.set:
        args += ["--set", kv]
    ours = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    lanes = []
    unmatched = []
    worst_center = 0.0
    worst_width = 0.0
    line_mismatches = 0
    for ml in md["lanes"]:
        name = "%s->%s[%d]" % (ml["road"][0], ml["road"][1], ml["lane_index"])
        samples = [(p[1], p[2], p[3]) for p in ml["centerline"]]
        best = None
        for ol in ours["lanes"]:
            worst = 0.0
            for x, y, h in samples:
                d, dh = distance_to_lane(ol, x, y, h)
                if dh > 0.2:
                    d = math.inf
                worst = max(worst, d)
                if worst == math.inf:
                    break
            # Several of our lanes may lie on the same centre line (MetaDrive's Parking Lot builds
            # overlapping roads along its aisle): among those within the tolerance, the one of
            # the same length is the counterpart.
            key = (worst > a.center_tol, abs(ol["length"] - ml["length"]) if worst <= a.center_tol
                   else worst)
            if best is None or key < best[0]:
                best = (key, worst, ol)
        _, d, ol = best
        rec = {"metadrive": name, "center_m": round(d, 4) if d != math.inf else None}
        if d == math.inf or d > a.center_tol:
            rec["reason"] = "no lane of ours within %.2f m" % a.center_tol
            if d != math.inf:
                rec["nearest"] = "%s[%d]" % (ol["road"], ol["lane"])
            unmatched.append(rec)
            lanes.append(rec)
            continue
        rec["ours"] = "%s[%d]" % (ol["road"], ol["lane"])
        dw = abs(ml["width"] - ol["width"])
        rec["width_err_m"] = round(dw, 4)
        md_lines = [line_kind(t) for t in ml["line_types"]]
        our_lines = [line_kind(ol["left_line"]), line_kind(ol["right_line"])]
        rec["lines"] = {"metadrive": ml["line_types"], "ours": [ol["left_line"], ol["right_line"]]}
        problems = []
        if dw > a.width_tol:
            problems.append("width %.3f against %.3f" % (ol["width"], ml["width"]))
        if md_lines != our_lines:
            problems.append("lines %s against %s" % (our_lines, md_lines))
            line_mismatches += 1
        worst_center = max(worst_center, d)
        worst_width = max(worst_width, dw)
        if problems:
            rec["reason"] = "; ".join(problems)
            unmatched.append(rec)
        lanes.append(rec)

    slot_unmatched = []
    for ms in md["spawn_slots"]:
        mx, my = ms["position"]
        best = min((math.hypot(mx - s["position"][0], my - s["position"][1])
                    for s in ours["spawn_slots"]), default=math.inf)
        if best > a.slot_tol:
            slot_unmatched.append({"metadrive": ms["identifier"], "position": ms["position"],
                                   "nearest_m": round(best, 3)})
    md_slots = [tuple(s["position"]) for s in md["spawn_slots"]]
    extra_slots = [s for s in ours["spawn_slots"]
                   if min((math.hypot(s["position"][0] - x, s["position"][1] - y)
                           for x, y in md_slots), default=math.inf) > a.slot_tol]
    report = {
        "scene": a.scene,
        "metadrive_lanes": len(md["lanes"]),
        "our_lanes": len(ours["lanes"]),
        "matched": len(md["lanes"]) - len(unmatched),
        "unmatched": len(unmatched),
        "center_err_max_m": round(worst_center, 4),
        "width_err_max_m": round(worst_width, 4),
        "line_type_mismatches": line_mismatches,
        "metadrive_spawn_slots": len(md["spawn_slots"]),
        "our_spawn_slots": len(ours["spawn_slots"]),
        "spawn_slots_unmatched": len(slot_unmatched),
        "our_extra_spawn_slots": len(extra_slots),
        "unmatched_lanes": unmatched,
        "unmatched_spawn_slots": slot_unmatched[:20],
    }
    if a.details:
        report["lanes"] = lanes
    print(json.dumps(report, indent=1))
    ok = not unmatched and not slot_unmatched and not extra_slots
    return 0 if ok or not a.check else 1


if __name__ == "__main__":
    sys.exit(main())

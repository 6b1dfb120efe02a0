"""MetaDrive 0.2.5 observation -> the observation our policies were trained on.

A pure function of MetaDrive's observation vector and a few values read from the MetaDrive
vehicle (`vehicle_state`): its steering, its last applied action and, in the Tollgate, this
agent's own steps inside the toll block. File/line references: ours are /work/main paths, theirs
are paths in the MetaDrive-0.2.5 tree (/work/md/metadrive-0.2.5).

Frames. MetaDrive reports positions in Panda3D's frame with y negated (panda_position,
metadrive/utils/coordinates_shift.py), so its reported frame is a mirror image of the physical
one; our frame is the physical one (measured on the spawn slots of all five scenes: our
(x, y, heading) = MetaDrive's (x, -y - 3.5, -heading)). MetaDrive computes every observation
entry in its reported frame, so each "left/right/clockwise" in its code must be mirrored to read
it physically. Steering: in both simulators a positive steering action turns the car physically
to the left (MetaDrive: heading decreases in its reported frame, i.e. counter-clockwise
physically; ours: heading increases, counter-clockwise in our frame; checked with
check_conventions.py), so our policies' steering goes to MetaDrive unchanged (STEER_SIGN = +1).

Entry by entry (ego block, then navigation, lidar, scene extras), ours vs MetaDrive:
 1. road-edge distances (2 values; 91-d scenes): ours sim/scene_observation.cpp:55-59 (left =
    0.5w + i*w - l on the route road's lane, /18), theirs metadrive/obs/state_obs.py:81-86 with
    base_vehicle.py:391-399 (lateral on the route road's lane 0 + w/2, /((3+1)*4.5)). Same
    physical quantities (MetaDrive's lateral axis points physically right and its lane 0 is the
    physically leftmost lane). Unchanged.
    Side detector instead (Bottleneck 4 rays / 50 m, Tollgate 72 / 20 m): ours
    sim/scene_observation.cpp:52-54 + sim/line_detector.cpp:98, ray i = heading turned clockwise
    by i*360/n degrees (ray 0 straight ahead). Theirs distance_detector.py:202-207 SideDetector:
    set_start_phase_offset(90), ray i at heading + 90 + i*360/n degrees in the reported frame
    (get_laser_end, utils/math_utils.py:68), i.e. physically clockwise starting from the RIGHT.
    So ours[i] = theirs[(i - n/4) mod n]: rotated by a quarter turn (SIDE_SHIFT below).
 2. heading alignment: ours :63, cos(heading, lane's right normal)/2+1/2; theirs state_obs.py:91
    heading_diff (base_vehicle.py:429-453, lateral = get_vertical_vector(...)[1], the reported
    frame's left normal = physically right). Unchanged.
 3. speed (v+1)/81: ours :64, theirs state_obs.py:94. Unchanged.
 4. steering: ours :69 (real wheel angle / 40 degrees, policies trained without
    metadrive_steering_obs / metadrive_ego_obs), theirs state_obs.py:97 with
    base_vehicle.py:85 MAX_STEERING = 60: the normalised steering in [-1, 1] divided by 60.
    REPLACED by (steering + 1)/2 with MetaDrive's normalised steering (base_vehicle.py:354, set
    at once from the action; wheel angle = steering * 40 degrees).
 5. previous action (2 values): ours :70-72 the last applied (clipped) action, theirs
    state_obs.py:100-101 last_current_action[0], the older entry of a 2-deque
    (base_vehicle.py:165, 245), i.e. the action before the last one. REPLACED by
    last_current_action[-1] (the clipped action MetaDrive applied this step), steering sign
    mapped by STEER_SIGN.
 6. yaw rate |dheading|/0.1: ours :73, theirs state_obs.py:104-110. Unchanged.
 7. lateral position on the lane (91-d scenes): ours :80 positive to the left, theirs
    state_obs.py:122-124 positive physically right (and on vehicle.lane, the lane it is on,
    where ours takes the route road's lane it is on, or lane 0 when it is off the route).
    REPLACED by 1 - x (the clip is symmetric).
    Lane-line detector instead (4 rays / 20 m, Bottleneck and Tollgate): ours :74-77 same ray
    convention as the side detector; theirs distance_detector.py:210-217 LaneLineDetector also
    set_start_phase_offset(90). Rotated by a quarter turn, as the side detector.
    What the rays hit also differs. Ours sees every lane line as a solid line
    (sim/line_detector.cpp:24-36: the whole boundary of every line that is not "none"). Theirs
    hits the lines' physical ghost boxes, and a broken line is dashes of STRIPE_LENGTH with gaps
    as long (component/lane/abs_lane.py:155-167 construct_broken_line), so a ray across a
    broken line passes through a gap about half the time and reads the next line or 1. Not
    correctable from the vector: with `lane_lines=LaneLineRays(env)` (state["lane_line"])
    the 4 rays are recomputed our way from MetaDrive's own lane geometry (a diagnostic variant,
    drive_our_policies.py --lane-lines ours).
 8. navigation (10 values; not in the Tollgate): ours :83-99, theirs
    base_navigation.py:126-176 (checkpoint at the road centre's end, capped at 50 m, projected
    on heading and on the reported frame's left normal = physically right; radius, direction
    +1 = MetaDrive's clockwise in the reported frame = physically a right turn, arc angle).
    Unchanged. (Theirs takes the radius of the road's lane 0, base_navigation.py:155, ours of
    the lane the car is on, scene_observation.cpp:97; differs by lane_index*3.5/(60+n*3.5) on
    arcs only; not corrected.)
 9. lidar (72 rays): ours sim/lidar.cpp:80 ray i clockwise by i*5 degrees from the heading;
    theirs lidar.py + distance_detector.py:109 (no phase offset), ray i at heading + i*5
    degrees in the reported frame = physically clockwise. Same order. Unchanged.
10. Tollgate flags (2): ours sim/scenes/tollgate.cpp:116-124 (not MetaDrive's rules): [inside
    the toll block, this agent's own steps inside >= 30, kept after it leaves]; theirs
    marl_tollgate.py:96-104: [inside, in_toll_time > 30] and both 0 outside the block, with
    in_toll_time a counter of the observation object (reset only by the env's reset,
    marl_tollgate.py:93), and every agent's observation is that one object. REPLACED by ours,
    from the per-agent count kept by TollCounter, for a policy trained on our rules; a policy
    trained with tollgate_metadrive_rules (which share one counter as MetaDrive does) reads
    MetaDrive's own.
"""
import numpy as np

STEER_SIGN = 1.0  # our steering action = STEER_SIGN * MetaDrive's (both: positive = left)
WAIT_STEPS = 30   # sim/scenes/tollgate.cpp kWaitSteps


def layout(scene):
    """Index ranges of the blocks of the (common) observation layout."""
    side, ll = {"bottleneck": (4, 4), "tollgate": (72, 4)}.get(scene, (0, 0))
    n_side = side or 2
    blocks = {}
    k = 0
    blocks["side" if side else "edges"] = (k, k + n_side); k += n_side
    for name in ("heading", "speed", "steering", "prev_steer", "prev_throttle", "yaw_rate"):
        blocks[name] = (k, k + 1); k += 1
    n_ll = ll or 1
    blocks["lane_line" if ll else "lateral"] = (k, k + n_ll); k += n_ll
    if scene != "tollgate":
        blocks["navigation"] = (k, k + 10); k += 10
    blocks["lidar"] = (k, k + 72); k += 72
    if scene == "tollgate":
        blocks["toll"] = (k, k + 2); k += 2
    return blocks


OBS_DIM = {"roundabout": 91, "intersection": 91, "parking_lot": 91, "bottleneck": 96, "tollgate": 156}


def _rotate(block, quarter_sign=1):
    """ours[i] = theirs[(i - n/4) mod n]: MetaDrive's detector rays start a quarter turn
    clockwise of ours (at the right instead of straight ahead)."""
    n = len(block)
    idx = (np.arange(n) - quarter_sign * (n // 4)) % n
    return block[idx]


def vehicle_state(vehicle, steer_sign=STEER_SIGN, toll_steps=0):
    """What adapt() needs from a MetaDrive vehicle after env.step (or reset)."""
    last = vehicle.last_current_action[-1]
    return {"steering": steer_sign * float(vehicle.steering),
            "last_action": (steer_sign * float(last[0]), float(last[1])),
            "toll_steps": int(toll_steps)}


# The observation conventions a policy trained with (its scene config's fields; sim/scene_config.h).
# Runs before the scenes followed MetaDrive's detectors (road_network_version 1) saved
# detectors_start_ahead true; the entries above describe those. A policy trained on MetaDrive's
# detector convention reads the two detectors unrotated.
LEGACY_CONVENTIONS = dict(detectors_start_ahead=True, metadrive_ego_obs=False, metadrive_steering_obs=False,
                          tollgate_metadrive_rules=False)


def conventions(config_text):
    """The observation conventions in a policy's saved config (copo_sdp Policy.config_text)."""
    conv = dict(LEGACY_CONVENTIONS)
    for line in config_text.splitlines():
        key, _, value = line.strip().partition(":")
        if key in conv:
            conv[key] = value.strip() == "true"
    return conv


def adapt(scene, md_obs, state, conv=LEGACY_CONVENTIONS):
    """MetaDrive's observation of one agent -> the one a policy with conventions `conv` reads
    (float32, OBS_DIM[scene] values)."""
    o = np.array(md_obs, dtype=np.float32, copy=True)
    if o.shape != (OBS_DIM[scene],):
        raise ValueError(f"{scene}: MetaDrive observation of {o.shape}, expected {OBS_DIM[scene]}")
    b = layout(scene)
    turn = _rotate if conv["detectors_start_ahead"] else (lambda block: block)
    if "side" in b:
        a, e = b["side"]
        o[a:e] = turn(o[a:e])
    if not conv["metadrive_ego_obs"]:
        if not conv["metadrive_steering_obs"]:
            o[b["steering"][0]] = np.clip((state["steering"] + 1.0) / 2.0, 0.0, 1.0)
        o[b["prev_steer"][0]] = np.clip((state["last_action"][0] + 1.0) / 2.0, 0.0, 1.0)
        o[b["prev_throttle"][0]] = np.clip((state["last_action"][1] + 1.0) / 2.0, 0.0, 1.0)
    if "lateral" in b:
        if not conv["metadrive_ego_obs"]:
            i = b["lateral"][0]
            o[i] = 1.0 - o[i]
    else:
        a, e = b["lane_line"]
        o[a:e] = state["lane_line"] if state.get("lane_line") is not None else turn(o[a:e])
    if "toll" in b and not conv["tollgate_metadrive_rules"]:
        # A policy trained with MetaDrive's rules reads MetaDrive's own flags (10 above).
        a, _ = b["toll"]
        inside = state.get("toll_inside", False)
        o[a] = 1.0 if inside else 0.0
        o[a + 1] = 1.0 if state["toll_steps"] >= WAIT_STEPS else 0.0
    return o


class TollCounter:
    """Our Tollgate's per-agent wait: steps an agent has spent inside the toll block (on its
    route), kept after it leaves (sim/scenes/tollgate.cpp breaks_rule)."""

    def __init__(self):
        self.steps = {}

    def reset(self):
        self.steps = {}

    def update(self, agent_id, vehicle):
        from metadrive.component.pgblock.tollgate import TollGate
        inside = vehicle.navigation.current_road.block_ID() == TollGate.ID
        if inside:
            self.steps[agent_id] = self.steps.get(agent_id, 0) + 1
        return inside, self.steps.get(agent_id, 0)


class LaneLineRays:
    """Our lane-line detector (sim/line_detector.cpp: every line that is not "none" as a solid
    polyline; ray i = heading turned clockwise by i*360/n degrees, value = distance / range)
    evaluated on MetaDrive's own lanes. MetaDrive's reported frame is mirrored, so "clockwise"
    physically is +i*360/n there (the convention of its lidar)."""

    def __init__(self, env, num_rays=4, distance=20.0):
        import math
        from metadrive.component.lane.straight_lane import StraightLane
        self.n, self.range = num_rays, distance
        segs = []
        graph = env.current_map.road_network.graph
        for _from, tos in graph.items():
            for _to, lanes in tos.items():
                for lane in lanes:
                    w = lane.width_at(0) if hasattr(lane, "width_at") else lane.width
                    for side, lt in zip((-1, 1), lane.line_types):
                        if lt == "none":
                            continue
                        k = 2 if isinstance(lane, StraightLane) else max(2, int(math.ceil(lane.length)) + 1)
                        pts = [lane.position(lane.length * j / (k - 1), side * w / 2) for j in range(k)]
                        segs += [(pts[j][0], pts[j][1], pts[j + 1][0], pts[j + 1][1]) for j in range(k - 1)]
        self.segs = np.array(segs, dtype=np.float64)

    def scan(self, vehicle):
        x, y = vehicle.position
        h = vehicle.heading_theta
        s = self.segs
        near = (np.minimum(s[:, 0], s[:, 2]) < x + self.range) & (np.maximum(s[:, 0], s[:, 2]) > x - self.range) & \
               (np.minimum(s[:, 1], s[:, 3]) < y + self.range) & (np.maximum(s[:, 1], s[:, 3]) > y - self.range)
        s = s[near]
        out = np.ones(self.n, np.float32)
        if len(s) == 0:
            return out
        ax, ay = s[:, 0] - x, s[:, 1] - y
        ex, ey = s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]
        for i in range(self.n):
            t = h + i * 2 * np.pi / self.n
            dx, dy = np.cos(t), np.sin(t)
            den = dx * ey - dy * ex
            ok = np.abs(den) > 1e-12
            den = np.where(ok, den, 1.0)
            tt = (ax * ey - ay * ex) / den
            uu = (ax * dy - ay * dx) / den
            hit = ok & (tt >= 0) & (tt <= self.range) & (uu >= 0) & (uu <= 1)
            if hit.any():
                out[i] = min(1.0, tt[hit].min() / self.range)
        return out

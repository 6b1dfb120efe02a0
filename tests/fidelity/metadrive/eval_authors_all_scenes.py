#!/usr/bin/env python3
"""The CoPO authors' released policies in MetaDrive 0.2.5 on all five scenes: the reference
pack's evaluation (../shared/tools/metadrive/eval_authors_policies.py, which knows the
Intersection and the Roundabout) with the Tollgate, the Bottleneck and the Parking Lot added at
their default agent counts, crash_done on as for the other two. Same arguments as that script;
the policy names take the scene suffixes tollgate, bottle and parking. Run the Parking Lot with
PYTHONHASHSEED=0 (its destinations iterate a set of roads).

  python3 eval_authors_all_scenes.py --tools ../shared/tools/metadrive --ckpt-dir DIR \
      --policies copo_tollgate,ippo_tollgate --episodes 20 --out authors_more.csv
"""
import argparse
import importlib.util
import os
import sys


def main():
    ap = argparse.ArgumentParser(add_help=False)
    ap.add_argument("--tools", required=True, help="the folder of eval_authors_policies.py")
    known, rest = ap.parse_known_args()
    path = os.path.join(known.tools, "eval_authors_policies.py")
    spec = importlib.util.spec_from_file_location("eval_authors_policies", path)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    m.ENV_CFG.update({
        "tollgate": ("metadrive.envs.marl_envs.marl_tollgate", "MultiAgentTollgateEnv",
                     dict(num_agents=40, crash_done=True)),
        "bottle": ("metadrive.envs.marl_envs.marl_bottleneck", "MultiAgentBottleneckEnv",
                   dict(num_agents=20, crash_done=True)),
        "parking": ("metadrive.envs.marl_envs.marl_parking_lot", "MultiAgentParkingLotEnv",
                    dict(num_agents=10, crash_done=True)),
    })
    m.SCENE_NAME.update({"tollgate": "tollgate", "bottle": "bottleneck", "parking": "parking_lot"})
    sys.argv = [path] + rest
    m.main()


if __name__ == "__main__":
    main()

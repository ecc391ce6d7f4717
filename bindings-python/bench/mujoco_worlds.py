"""The three worlds in MuJoCo without rendering: wall time, and where it goes.

Runs the mission of each world (t1, t2, t3; seed 0 unless given) with the loop of
``delkit.warehouse.run`` (``obs = world.step(cmds); cmds = mission.step(obs)``) and splits each
run's wall time into the executor (``Mission.step``: SLAM, fusion, mu, navigation, in Rust with
the GIL released), MuJoCo's physics (``mj_step``), the lidars (one ``mj_multiRay`` per robot per
scan, with the noise drawn in numpy), the rest of ``MujocoWorld.step`` in Python (commands,
odometry, bumper, observation dicts) and the loop itself.

    .venv/bin/python bindings-python/bench/mujoco_worlds.py [--seed N] [--worlds t1,t2,t3]
"""

import argparse
import time

from delkit import warehouse
from delkit.mujoco import MujocoWorld


def run(layout, world, seed):
    started = time.perf_counter()
    w = MujocoWorld(layout, world, seed=seed)
    mission = warehouse.Mission(layout, seed=seed)
    setup = time.perf_counter() - started
    executor = 0.0
    obs = w.observe()
    while True:
        tick = time.perf_counter()
        cmds = mission.step(obs)
        executor += time.perf_counter() - tick
        if mission.finished:
            break
        obs = w.step(cmds)
    wall = time.perf_counter() - started
    finish = mission.finish
    t = w.timings
    return {
        "world": world,
        "reached": finish.get("reached_goal"),
        "bay": finish.get("crossed_bay"),
        "sim_s": w.time,
        "wall_s": wall,
        "setup": setup,
        "executor": executor,
        "physics": t["physics"],
        "lidar": t["lidar"],
        "world_py": t["world"] - t["physics"] - t["lidar"],
        "loop": wall - setup - executor - t["world"],
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--worlds", default="t1,t2,t3")
    args = parser.parse_args()
    layout = warehouse.Layout.default()
    rows = [run(layout, w, args.seed) for w in args.worlds.split(",")]
    keys = ["setup", "executor", "physics", "lidar", "world_py", "loop"]
    print(f"{'world':5} {'reached':7} {'bay':3} {'sim s':>6} {'wall s':>7} "
          + " ".join(f"{k:>9}" for k in keys))
    for r in rows:
        print(f"{r['world']:5} {str(r['reached']):7} {str(r['bay']):3} {r['sim_s']:6.1f} "
              f"{r['wall_s']:7.2f} " + " ".join(f"{r[k]:9.2f}" for k in keys))
    total = {k: sum(r[k] for r in rows) for k in ["wall_s", "sim_s", *keys]}
    print(f"{'all':5} {'':7} {'':3} {total['sim_s']:6.1f} {total['wall_s']:7.2f} "
          + " ".join(f"{total[k]:9.2f}" for k in keys))
    print("shares of wall: " + ", ".join(
        f"{k} {100 * total[k] / total['wall_s']:.1f} %" for k in keys))
    print(f"{total['sim_s'] / total['wall_s']:.1f}x real time; "
          f"physics alone {total['sim_s'] / max(total['physics'], 1e-9):.0f}x, "
          f"lidar {1000 * total['lidar'] / (total['sim_s'] * 30):.2f} ms a scan")


if __name__ == "__main__":
    main()

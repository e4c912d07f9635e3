"""Fabricated results in the apps' JSON shapes (docs/outputs.md), for claim rules whose verdict
is known by construction."""

import random


def mc_result(per_estimator, seed=1):
    """A Monte-Carlo result: per_estimator maps a name to a list of per-run dicts (metric keys;
    "failed" optional)."""
    filters = []
    for name, runs in per_estimator.items():
        recs = []
        for i, r in enumerate(runs):
            rec = {"run": i, "failed": False, "diverged": False}
            rec.update(r)
            recs.append(rec)
        filters.append({"name": name, "per_run": recs})
    n = len(next(iter(per_estimator.values())))
    return {"filters": filters, "runs": n, "seed": seed, "poses": 100}


def runs(n, rmse, nees, seed=0, rmse_sd=0.0, nees_sd=0.0, cpu=None, cpu_sd=0.0):
    """n runs with position RMSE and pose NEES drawn around the given values (a fixed RNG)."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        r = {"robot_position_rmse_m": max(1e-6, rmse + rng.gauss(0, rmse_sd)),
             "robot_pose_nees": max(1e-6, nees + rng.gauss(0, nees_sd))}
        if cpu is not None:
            r["cpu_time_s"] = max(1e-6, cpu + rng.gauss(0, cpu_sd))
        out.append(r)
    return out


def shifted(base, rmse_factor=1.0, nees=None, cpu_factor=None, seed=0, jitter=0.0):
    """The runs `base` with each RMSE multiplied (paired: same runs), NEES replaced if given."""
    rng = random.Random(seed)
    out = []
    for r in base:
        s = dict(r)
        s["robot_position_rmse_m"] = r["robot_position_rmse_m"] * rmse_factor * (
            1 + rng.uniform(-jitter, jitter))
        if nees is not None:
            s["robot_pose_nees"] = nees * (1 + rng.uniform(-jitter, jitter))
        if cpu_factor is not None:
            s["cpu_time_s"] = r["cpu_time_s"] * cpu_factor * (1 + rng.uniform(-jitter, jitter))
        out.append(s)
    return out


def replay_result(values, failed=()):
    """A replay result: values maps a name to its position RMSE; names in `failed` failed."""
    return {"filters": [{"name": n, "robot_position_rmse_m": v,
                         "failure": "health check" if n in failed else None}
                        for n, v in values.items()]}

"""The studies: each runs apps and returns what the sections and the claims read. Nothing
here computes a figure; the apps do (docs/report.md, "The studies")."""

import os
import shutil
import subprocess

from .names import ROOT
from .runner import load, load_required, remove_if_exists

# Study sizes: (full, quick).
SIZES = {
    "table1_runs": (50, 10), "table1_loops": (10, 3),
    "table2_runs": (50, 10), "table2_loops": (10, 3),
    "lownoise_runs": (20, 6),
    "indoor_loops": (11, 3),
    "indoor_mc_runs": (50, 20), "indoor_mc_loops": (11, 2),
    "mrclam_robots": ("1 2 3 4 5", "1"), "mrclam_max_poses": (0, 6000),
    "vp_max_poses": (0, 1500), "vp_cpu_repeats": (6, 6),
    "perf_landmarks": ("50,100,200,400,800", "25,50,100,200"), "perf_budget": (60, 5),
    "perf_rounds": (3, 1), "perf_batch": ("0.04", "0.01"),
    "obs_loops": (3, 1),
}
SEED = 1  # the seed of every single study and of the first Monte-Carlo block
# Table I and Table II run as blocks with these seeds; the claims pool them (docs/report.md,
# "Seed blocks").
SEED_BLOCKS = [1, 2, 3, 4]
# The estimators of the indoor Monte Carlo (C9, C11, C12).
INDOOR_MC_FILTERS = "ideal-ekf,std-ekf,oc-ekf,std-ukf,oc-ukf,isam-like,isam-1.6"
# The two smoothers, named after "all" (which leaves them out).
SMOOTHERS = "isam-like,isam-1.6"


def block_key(key, seed):
    """json/<key>.json for the first block (the one the sections show), <key>.seed<S> after."""
    return key if seed == SEED_BLOCKS[0] else "%s.seed%d" % (key, seed)


def montecarlo_blocks(rep, key, scenario, runs, loops, filters):
    """The study at every seed of SEED_BLOCKS: a list of results, the first with figures."""
    return [rep.montecarlo(block_key(key, s), scenario, runs, loops, filters, s,
                           plot=(s == SEED_BLOCKS[0])) for s in SEED_BLOCKS]


def run_table1(rep):
    loops = rep.size("table1_loops") if rep.q else 0
    blocks = montecarlo_blocks(rep, "table1", "table1", rep.size("table1_runs"), loops,
                               "all," + SMOOTHERS)
    main = dict(blocks[0])
    main["blocks"] = blocks
    main["clear"] = rep.montecarlo("table1-clear", "table1-clear", rep.size("table1_runs"),
                                   loops, "all", SEED)
    return main


def run_table2(rep):
    loops = rep.size("table2_loops") if rep.q else 0
    blocks = montecarlo_blocks(rep, "table2", "table2", rep.size("table2_runs"), loops, "all")
    plain = dict(blocks[0])
    plain["blocks"] = blocks
    low = rep.montecarlo("table2-low-noise", "table2-low-noise", rep.size("lownoise_runs"),
                         loops, "all", SEED)
    return {"plain": plain, "low_noise": low}


def run_indoor(rep):
    r = rep.runner
    clog = rep.path("json", "indoor.clog")
    r.run("indoor", [r.app("ocslam-simulate"), "-q", "--scenario", "indoor", "--seed", str(SEED),
                     "--loops", str(rep.size("indoor_loops")), "--out", clog])
    ref = rep.path("json", "indoor.ref")
    r.run("indoor", [r.app("ocslam-map"), "-q", "-i", clog, "--out", ref,
                     "--json", rep.path("json", "indoor.map.json")], "indoor.map.txt")
    r.run("indoor", [r.app("ocslam-replay"), "-q", "-i", clog, "-f", "all," + SMOOTHERS, "-r", ref,
                     "--json", rep.path("json", "indoor.vs_map.json")] +
          rep.plot_args("indoor_vs_map"), "indoor.vs_map.txt")
    r.run("indoor", [r.app("ocslam-replay"), "-q", "-i", clog, "-f", "all," + SMOOTHERS,
                     "--json", rep.path("json", "indoor.vs_truth.json")], "indoor.vs_truth.txt")
    remove_if_exists(clog, ref)  # regenerated from the seed; the report keeps the results
    # The claims' evidence: a Monte Carlo of the indoor scenario against the truth.
    mc = rep.montecarlo("indoor-mc", "indoor", rep.size("indoor_mc_runs"),
                        rep.size("indoor_mc_loops"), INDOOR_MC_FILTERS, SEED, plot=False)
    return {"map": load(rep.path("json", "indoor.map.json")),
            "vs_map": load(rep.path("json", "indoor.vs_map.json")),
            "vs_truth": load(rep.path("json", "indoor.vs_truth.json")),
            "mc": mc}


def run_mrclam(rep):
    folders = [d for d in (rep.dataset("mrclam7"), rep.dataset("mrclam1")) if d]
    if rep.q:
        folders = folders[:1]
    if not folders:
        return {"absent": "no mrclam7 or mrclam1 in %s" % rep.args.datasets}
    out = rep.path("json", "mrclam")
    env = dict(os.environ, OCSLAM_BIN=os.path.join(rep.args.bin, "apps"))
    if not rep.figures:
        env["OCSLAM_PYTHON"] = "/nonexistent"
    argv = ["bash", os.path.join(ROOT, "tools", "table3.sh"), "--out", out,
            "--robots", rep.size("mrclam_robots"), "--datasets", rep.args.datasets,
            "--jobs", str(rep.args.threads)]
    rep.runner.run("mrclam", argv + rep.limit("mrclam_max_poses") + folders, "mrclam.txt",
                   env=env)
    res = {"folders": {}}
    for folder in folders:
        name = os.path.basename(folder)
        robots = {}
        for rb in rep.size("mrclam_robots").split():
            tag = os.path.join(out, "%s_r%s" % (name, rb))
            if not os.path.exists(tag + ".map.json"):
                continue
            robots[rb] = {"map": load(tag + ".map.json"), "vs_map": load(tag + ".vs_map.json"),
                          "vs_vicon": load(tag + ".vs_vicon.json")}
            if os.path.isdir(tag + ".plots") and rep.figures:
                dst = rep.path("figures", "%s_r%s" % (name, rb))
                shutil.copytree(tag + ".plots", dst, dirs_exist_ok=True)
        res["folders"][name] = robots
    # What the odometry calibration and the KNOWN priors do, on mrclam7 robot 1 (the
    # Table III runs above have both): the filters with the odometry as recorded, and the MAP
    # with neither.
    m7 = rep.dataset("mrclam7")
    if m7:
        r = rep.runner
        base = [m7, "--robot", "1"] + rep.limit("mrclam_max_poses")
        r.run("mrclam", [r.app("ocslam-replay"), "-q", "-i"] + base +
              ["-f", "std-ekf,std-ukf,oc-ukf", "--json",
               os.path.join(out, "ablation_recorded.json")], "mrclam_ablation.txt")
        # What the leave-one-out noise changes: the calibrated odometry with the fixed noise.
        r.run("mrclam", [r.app("ocslam-replay"), "-q", "-i"] + base +
              ["--odometry-scale", "auto", "--mrclam-noise", "fixed",
               "-f", "std-ekf,std-ukf,oc-ukf", "--json",
               os.path.join(out, "ablation_fixed_noise.json")], "mrclam_ablation_noise.txt")
        r.run("mrclam", [r.app("ocslam-map"), "-q", "-i"] + base +
              ["--out", os.path.join(out, "ablation_plain.ref"), "--json",
               os.path.join(out, "ablation_plain_map.json")], "mrclam_ablation_map.txt")
        res["ablation"] = {"recorded": load(os.path.join(out, "ablation_recorded.json")),
                           "fixed_noise": load(os.path.join(out, "ablation_fixed_noise.json")),
                           "plain_map": load(os.path.join(out, "ablation_plain_map.json"))}
    # The references are large and regenerated by the command: keep the JSON only.
    for f in os.listdir(out):
        p = os.path.join(out, f)
        if f.endswith(".ref") or os.path.isdir(p):
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    return res


def run_victoria(rep):
    res = {}
    r = rep.runner
    mp = rep.limit("vp_max_poses")
    raw = rep.dataset("victoria_park_raw")
    if raw:
        r.run("victoria", [r.app("ocslam-replay"), "-q", "-i", raw, "-f",
                           "std-ekf,oc-ekf,std-ukf,oc-ukf," + SMOOTHERS,
                           "--json", rep.path("json", "victoria_raw.json")] + mp +
              rep.plot_args("victoria_raw"), "victoria_raw.txt")
        res["raw"] = load(rep.path("json", "victoria_raw.json"))
    else:
        res["raw_absent"] = "no victoria_park_raw in %s" % rep.args.datasets
    graph = rep.dataset("victoria_park_isam")
    if graph and os.path.isfile(os.path.join(graph, "victoria_park.txt")):
        graph = os.path.join(graph, "victoria_park.txt")
        ref = rep.path("json", "victoria_graph.ref")
        r.run("victoria", [r.app("ocslam-map"), "-q", "-i", graph, "--out", ref,
                           "--json", rep.path("json", "victoria_graph.map.json")] + mp,
              "victoria_graph.map.txt")
        r.run("victoria", [r.app("ocslam-replay"), "-q", "-i", graph, "-r", ref, "-f",
                           "std-ekf,oc-ekf,std-ukf,oc-ukf," + SMOOTHERS,
                           "--json", rep.path("json", "victoria_graph.json")] + mp,
              "victoria_graph.txt")
        res["graph"] = load(rep.path("json", "victoria_graph.json"))
        res["graph_map"] = load(rep.path("json", "victoria_graph.map.json"))
        # C14's CPU ratios: the estimators it compares, replayed again (the first repetition
        # is the replay above).
        reps = [res["graph"]]
        for k in range(2, rep.size("vp_cpu_repeats") + 1):
            path = rep.path("json", "victoria_graph.cpu%d.json" % k)
            r.run("victoria", [r.app("ocslam-replay"), "-q", "-i", graph, "-r", ref, "-f",
                               "oc-ukf," + SMOOTHERS, "--json", path] + mp,
                  "victoria_graph.cpu%d.txt" % k)
            reps.append(load(path))
        res["graph_cpu_repeats"] = reps
        remove_if_exists(ref)
    else:
        res["graph_absent"] = "no victoria_park_isam in %s" % rep.args.datasets
    return res


def run_cost(rep):
    perf = rep.runner.app("ocslam-perf")
    if perf is None:
        return {"absent": "ocslam-perf is not built in %s" % rep.args.bin}
    path = rep.path("json", "cost.json")
    rep.runner.run("cost", [perf, "--skip-victoria", "--skip-memory",
                            "--landmarks", rep.size("perf_landmarks"),
                            "--scaling-rounds", str(rep.size("perf_rounds")),
                            "--batch", rep.size("perf_batch"),
                            "--full-ukf-budget", str(rep.size("perf_budget")),
                            "--json", path], "cost.txt")
    res = load_required(path)
    if rep.figures:
        draw_cost_figure(rep.python, path, rep.path("figures", "cost"))
    return res


def run_observability(rep):
    r = rep.runner
    clog = rep.path("json", "observability.clog")
    r.run("observability", [r.app("ocslam-simulate"), "-q", "--scenario", "table1",
                            "--seed", str(SEED), "--loops", str(rep.size("obs_loops")),
                            "--out", clog])
    path = rep.path("json", "observability.json")
    r.run("observability", [r.app("ocslam-observability"), "-q", "-i", clog, "--json", path],
          "observability.txt")
    remove_if_exists(clog)
    return load_required(path)


STUDIES = [("table1", run_table1), ("table2", run_table2), ("indoor", run_indoor),
           ("mrclam", run_mrclam), ("victoria", run_victoria), ("cost", run_cost),
           ("observability", run_observability)]


def draw_cost_figure(python, src, folder):
    """Time per update against n, log-log, one line per estimator (drawn here, not by an app)."""
    code = r'''
import json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
res = json.load(open(sys.argv[1]))
pts = res["scaling"]["points"]
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for k, key in enumerate(["update_s", "propagation_s"]):
    names = sorted({n for p in pts for n in p[key]})
    for name in names:
        xs = [p["n"] for p in pts if name in p[key]]
        ys = [1e6 * p[key][name] for p in pts if name in p[key]]
        ax[k].loglog(xs, ys, marker="o", label=name)
    ax[k].set_xlabel("state size n")
    ax[k].set_ylabel("thread CPU time per call (us)")
    ax[k].set_title("per update" if k == 0 else "per propagation")
    ax[k].grid(True, which="both", alpha=0.3)
ax[0].legend(fontsize=8)
os.makedirs(sys.argv[2], exist_ok=True)
tmp = os.path.join(sys.argv[2], ".cost.png.tmp")
fig.savefig(tmp, bbox_inches="tight", format="png", dpi=80)
os.replace(tmp, os.path.join(sys.argv[2], "cost.png"))
'''
    subprocess.run([python, "-c", code, src, folder],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)



#!/usr/bin/python3
"""Runs on 2 and 3 MPI ranks (real mpirun) must give one rank's files bit for bit (docs/parallel.md):
every snapshot, checkpoint (contact history included) and diagnostics row. The ranks share the work
and re-share it at every neighbour-list rebuild (contact.rank_rebalance_imbalance = 1), so pairs
change hands many times and their springs must follow them. Cases:
  contacts  a cloud of 300 spheres falling on a floor under a uniform field: pair and wall contacts
  direct    the same cloud collapsing under direct-sum self-gravity, no walls
  demo      the embedded demo (HCP Didymos pile: tree gravity, spin-up, Voronoi/RVE analysis)
  domain    the contacts case with contact.rank_decomposition = "domain": each rank holds its own
            particles and a halo of ghosts, particles migrate with their springs at every halo plan
  domain-tree  the direct cloud under tree gravity (refreshed every 3 steps) in that mode; also 2 ranks
            for 1000 steps resumed on 3 ranks, against 1 rank straight
  restart   the demo on 2 ranks for 200 steps, resumed on 3 ranks to 400 s, against 1 rank straight
  study     the tiny study (pile, spin-up, T_c3 holds) with --ranks-per-job 2, in both decompositions:
            1 rank's tables
  domain-demo  the demo in that mode on 2 ranks: within 1e-6 of 1 rank (the spin controller's sums
            are added over the ranks in another order: round-off, not the same bits)
  limits    (with --limits) the whole demo spin-up: T_c1 and T_c2 on 2 ranks equal 1 rank's, in both
            decompositions
Usage: test_mpi_ranks.py RUBBLE MPIEXEC SCRATCH_DIR [--limits]"""
import csv
import os
import re
import shutil
import subprocess
import sys

try:
    import h5py  # noqa: F401
except ImportError as e:
    print(f"SKIP: {e}")
    sys.exit(77)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
compare_runs = __import__("compare-runs")
import h5py  # noqa: E402,F811

rubble, mpiexec, scratch = sys.argv[1], sys.argv[2], sys.argv[3]
limits = "--limits" in sys.argv[4:] or "--limits-only" in sys.argv[4:]
only_limits = "--limits-only" in sys.argv[4:]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
env = dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false", OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
mpi = [mpiexec, "--oversubscribe", "--bind-to", "none"]

cloud = ["--set", "initial.kind=\"cloud\"", "--set", "spin.enabled=false", "--set", "initial.n_particles=300",
         "--set", "initial.cloud_radius_m=60", "--set", "initial.particle_radius_m=5",
         "--set", "initial.total_mass_kg=2e11", "--set", "output.diagnostics_interval_s=25",
         "--set", "output.snapshot_interval_s=100", "--set", "output.checkpoint_interval_s=0",
         "--set", "contact.overlap_stop_fraction=0.5", "--set", "contact.overlap_warn_fraction=0.5"]
cases = {
    "contacts": cloud + ["--set", "gravity.method=\"none\"", "--set", "gravity.external_z_m_s2=-0.02",
                         "--set", "walls.kind=\"floor\"", "--set", "walls.floor_z_m=-66", "--set", "run.t_end_s=200"],
    "direct": cloud + ["--set", "gravity.method=\"direct\"", "--set", "run.t_end_s=200"],
    "demo": ["--set", "run.t_end_s=400", "--set", "output.snapshot_interval_s=200"],
}
# The contact case with each rank holding only its particles and a halo (RankDomain), re-cut and
# migrated at every halo plan (rank_rebalance_imbalance = 1): springs must follow their pairs.
domain = ["--set", "contact.rank_decomposition=\"domain\""]
cases["domain"] = [a.replace("run.t_end_s=200", "run.t_end_s=120") for a in cases["contacts"]] + domain
# The same cloud collapsing under tree gravity refreshed every 3 steps (the field is gathered from the
# ranks into a replicated tree and kept in the file order between refreshes).
cases["domain-tree"] = cloud + ["--set", "gravity.method=\"tree\"", "--set", "gravity.refresh_steps=3",
                                "--set", "run.t_end_s=120"] + domain


def run(ranks, args, out, extra=()):
    cmd = ([*mpi, "-np", str(ranks)] if ranks > 1 else []) + [rubble, "run", "-q", "--kokkos-threads=1", *args,
                                                              "--set", "contact.rank_rebalance_imbalance=1",
                                                              "-o", out, *extra]
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-3000:]}")
    return p.stdout


def same(a, b, files=None):
    names = files or sorted(f for f in os.listdir(a) if f.endswith(".h5"))
    others = sorted(f for f in os.listdir(b) if f.endswith(".h5"))
    problems = [f"{f}: only in {a}" for f in names if f not in others]
    if files is None:
        problems += [f"{f}: only in {b}" for f in others if f not in names]
    for f in names:
        if f in others:
            with h5py.File(os.path.join(a, f), "r") as x, h5py.File(os.path.join(b, f), "r") as y:
                compare_runs.compare(x, y, problems, f)
    return problems, len(names)


def close(a, b, files, rtol=1e-6):
    """Numerical agreement (not bits) of the datasets of these files: |x - y| <= rtol max|x| per dataset."""
    import numpy as np
    problems = []
    for f in files:
        with h5py.File(os.path.join(a, f), "r") as x, h5py.File(os.path.join(b, f), "r") as y:
            def visit(name, obj):
                if not isinstance(obj, h5py.Dataset) or compare_runs.ignored(name) or obj.dtype.kind not in "fiu":
                    return
                if name not in y:
                    problems.append(f"{f}: {name} only in {a}")
                    return
                u, v = np.asarray(obj[()], float), np.asarray(y[name][()], float)
                if u.shape != v.shape:
                    problems.append(f"{f}: {name} has shape {u.shape} and {v.shape}")
                    return
                scale = np.nanmax(np.abs(u)) if u.size else 0.0
                worst = np.nanmax(np.abs(u - v)) if u.size else 0.0
                if not worst <= rtol * max(scale, 1e-300):
                    problems.append(f"{f}: {name} differs by {worst:.3g} (scale {scale:.3g})")
            x.visititems(visit)
    return problems


def contacts_in(d):
    with h5py.File(os.path.join(d, "diagnostics.h5"), "r") as f:
        g = f["diagnostics"]
        return int(g["pair_contacts"][-1]), int(g["wall_contacts"][-1]) if "wall_contacts" in g else 0


failed = False
for name, args in ({} if only_limits else cases).items():
    one = os.path.join(scratch, f"{name}-1")
    run(1, args, one)
    for ranks in (2, 3):
        d = os.path.join(scratch, f"{name}-{ranks}")
        run(ranks, args, d)
        problems, n = same(one, d)
        if problems:
            failed = True
            print(f"FAIL: {name} on {ranks} ranks differs from 1 rank:\n  " + "\n  ".join(problems[:10]))
        else:
            print(f"PASS: {name} on {ranks} ranks: {n} files identical to 1 rank's "
                  f"(pair, wall contacts at the end: {contacts_in(one)})")

def restart_check(case, steps):
    """Restart at another rank count: the case on 2 ranks for `steps` steps, then on 3 ranks from its
    checkpoint to the end, against 1 rank straight (the final checkpoint and snapshot)."""
    split = os.path.join(scratch, f"{case}-restart-2-3")
    run(2, cases[case] + ["--set", f"run.max_steps={steps}"], split)
    run(3, cases[case], split, ["--resume"])
    straight = os.path.join(scratch, f"{case}-1")
    final = sorted(f for f in os.listdir(straight) if f.startswith("checkpoint_") and f.endswith(".h5"))[-1]
    problems, _ = same(straight, split, [final, final.replace("checkpoint_", "snap_")])
    if problems:
        print(f"FAIL: {case}: 2 ranks resumed on 3 differ from 1 rank straight:\n  " + "\n  ".join(problems[:10]))
        return False
    print(f"PASS: {case}: 2 ranks for {steps} steps, resumed on 3: {final} and its snapshot identical to 1 rank's")
    return True


# The demo (replicated) and the domain-decomposed tree-gravity cloud, whose 1000 steps end between two
# gravity refreshes (the kept field is read from the checkpoint).
if not only_limits and not all([restart_check("demo", 200), restart_check("domain-tree", 1000)]):
    failed = True


def domain_spin_check():
    """The demo (tree gravity, spin-up, Voronoi/RVE analysis) in the domain decomposition on 2 ranks: the
    spin controller's body sums are added over the ranks, so the same to round-off as 1 rank, not the
    same bits: every diagnostics column and the final snapshot within 1e-6 of each dataset's scale."""
    d = os.path.join(scratch, "domain-demo-2")
    run(2, cases["demo"] + domain, d)
    one = os.path.join(scratch, "demo-1")
    final = sorted(f for f in os.listdir(one) if f.startswith("snap_") and f.endswith(".h5"))[-1]
    problems = close(one, d, ["diagnostics.h5", final])
    if problems:
        print("FAIL: domain-demo on 2 ranks is not 1 rank's to round-off:\n  " + "\n  ".join(problems[:10]))
        return False
    print(f"PASS: domain-demo on 2 ranks: diagnostics.h5 and {final} within 1e-6 of 1 rank's")
    return True


if not only_limits and not domain_spin_check():
    failed = True


# holds.csv's trend columns (the creep test's changes over the hold and their t) are measurements of noise on
# a stable hold: the domain-decomposed run is 1 rank's only to round-off, so a trend of 1e-9 may differ in every
# digit. The changes are compared within 1% of their floors (CreepTestOptions); t is not compared.
TREND_FLOORS = {"theta_max_change_deg": 0.5, "eta_b_change": 2e-4, "coordination_change": 0.02}


def holds_rows(path):
    return list(csv.DictReader(open(path)))


def holds_differ(a, b):
    if len(a) != len(b):
        return [f"{len(a)} rows against {len(b)}"]
    problems = []
    for ra, rb in zip(a, b):
        for key in ra:
            if key in TREND_FLOORS:
                if abs(float(ra[key]) - float(rb[key])) > 0.01 * TREND_FLOORS[key]:
                    problems.append(f"{ra['period_h']} h {key}: {ra[key]} against {rb[key]}")
            elif not key.endswith("_t") and ra[key] != rb[key]:
                problems.append(f"{ra['period_h']} h {key}: {ra[key]!r} against {rb[key]!r}")
    return problems


def study_check():
    """The tiny study, every spin-up and hold on 2 ranks (rubble study --ranks-per-job 2): the same tables."""
    study = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "configs", "studies", "tiny.toml")
    tables = {}
    for label, ranks, extra in ((1, 1, []), (2, 2, []), ("2-domain", 2, domain)):
        d = os.path.join(scratch, f"study-{label}")
        cmd = [rubble, "study", study, "--dir", d, "-j", "1", "--ranks-per-job", str(ranks), "--status-interval", "0",
               "--mpi-launcher", " ".join(mpi + ["-np"]), *extra]
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            print(f"FAIL: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-3000:]}")
            return False
        tables[label] = (open(os.path.join(d, "table.csv")).read(), holds_rows(os.path.join(d, "holds.csv")))
    for ranks in (2, "2-domain"):
        if tables[1][0] != tables[ranks][0]:
            print(f"FAIL: the tiny study's table.csv with {ranks} ranks per job differs from 1 rank's")
            return False
        problems = holds_differ(tables[1][1], tables[ranks][1])
        if problems:
            print(f"FAIL: the tiny study's holds.csv with {ranks} ranks per job differs from 1 rank's: " + "; ".join(problems[:5]))
            return False
    print("PASS: the tiny study with 2 ranks per job (replicated, and domain-decomposed): table.csv identical to 1 "
          "rank's, holds.csv's verdicts and reasons identical and its trends within 1% of their floors")
    return True


if not only_limits and not study_check():
    failed = True

if limits:
    def tc(out):
        m = re.search(r"critical spin limits.*", out, re.S)
        return m.group(0) if m else "(no limits printed)"
    a = tc(run(1, [], os.path.join(scratch, "spinup-1")))
    for label, extra in (("", []), (" (domain decomposition)", domain)):
        b = tc(run(2, extra, os.path.join(scratch, "spinup-2" + ("-domain" if extra else ""))))
        if a != b:
            failed = True
            print(f"FAIL: the demo spin-up's limits differ{label}:\n1 rank:\n{a}\n2 ranks:\n{b}")
        else:
            print(f"PASS: the demo spin-up's limits on 2 ranks{label} equal 1 rank's:\n{a}")
sys.exit(1 if failed else 0)

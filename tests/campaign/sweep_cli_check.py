#!/usr/bin/env python3
"""`ismc sweep` as a user runs it (docs/sweeps.md):

- interrupted: a sweep stopped by SIGINT part-way keeps its finished runs (no half-written record), and the
  same command again makes only the missing runs and writes the runs.csv of an uninterrupted sweep, byte for
  byte;
- mpi (with --mpiexec): `mpiexec -n 2 ismc sweep` writes the runs.csv of the thread run, byte for byte.

Usage: sweep_cli_check.py --ismc BIN --source DIR {interrupted | mpi --mpiexec MPIEXEC}
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def spec_text(source, runs, duration):
    return (f"scenario: {source}/examples/two_link_table3_ismc.yaml\nseed: 2\nruns: {runs}\n"
            f"set: [sim.duration={duration}, output.trajectory_csv=false]\n"
            "random: {plant.payload.mass: {uniform: [0, 1]}, controller.lambda: {uniform: [1.5, 3], per_joint: true}}\n")


def run(cmd, env=None, timeout=600):
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def read(path):
    with open(path, "rb") as f:
        return f.read()


def interrupted(a, tmp):
    spec = os.path.join(tmp, "spec.yaml")
    with open(spec, "w") as f:
        f.write(spec_text(a.source, 300, 2.0))
    ref = os.path.join(tmp, "whole")
    run([a.ismc, "sweep", spec, "--out", ref, "--threads", "2"])
    cut = os.path.join(tmp, "cut")
    runs = os.path.join(cut, "runs")

    def records():
        return sorted(n for n in os.listdir(runs) if n.endswith(".json")) if os.path.isdir(runs) else []

    # First killed outright (SIGKILL: no handler runs), then stopped with SIGINT (the running runs finish).
    for sig in (signal.SIGKILL, signal.SIGINT):
        before = len(records())
        p = subprocess.Popen([a.ismc, "sweep", spec, "--out", cut, "--threads", "2"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
        deadline = time.time() + 120
        while time.time() < deadline and len(records()) < before + 10:
            time.sleep(0.01)
        p.send_signal(sig)
        p.communicate(timeout=120)
        kept = records()
        if p.returncode == 0 or len(kept) >= 300:
            sys.exit(f"FAIL: the sweep was not stopped by signal {sig} (exit {p.returncode}, {len(kept)} records)")
        if os.path.exists(os.path.join(cut, "runs.csv")):
            sys.exit("FAIL: a stopped sweep wrote runs.csv")
        for n in kept:
            json.loads(read(os.path.join(runs, n)))  # every record kept is whole
    r = run([a.ismc, "sweep", spec, "--out", cut, "--threads", "2"])
    rep = json.loads(r.stdout)
    if rep["resumed"] != len(kept) or rep["made"] != 300 - len(kept):
        sys.exit(f"FAIL: resumed {rep['resumed']} and made {rep['made']}, expected {len(kept)} and {300 - len(kept)}")
    if read(os.path.join(cut, "runs.csv")) != read(os.path.join(ref, "runs.csv")):
        sys.exit("FAIL: the resumed sweep's runs.csv differs from the uninterrupted one")
    print(f"ok: killed, then interrupted, with {len(kept)} of 300 runs kept; the resumed sweep made {rep['made']} and wrote the same runs.csv")


def mpi(a, tmp):
    spec = os.path.join(tmp, "spec.yaml")
    with open(spec, "w") as f:
        f.write(spec_text(a.source, 16, 0.5))
    threads = os.path.join(tmp, "threads")
    run([a.ismc, "sweep", spec, "--out", threads, "--threads", "2"])
    env = dict(os.environ)
    # This machine only: root may start ranks, and they talk over the loopback interface and shared memory.
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_btl": "self,vader,tcp", "OMPI_MCA_btl_tcp_if_include": "lo",
                "OMPI_MCA_oob_tcp_if_include": "lo", "OMPI_MCA_rmaps_base_oversubscribe": "1",
                "OMPI_MCA_plm_rsh_agent": ""})
    ranks = os.path.join(tmp, "ranks")
    r = run([a.mpiexec, "-n", "2", "--oversubscribe", a.ismc, "sweep", spec, "--out", ranks, "--threads", "1",
             "--quiet"], env=env)
    rep = json.loads(r.stdout)
    if rep["ranks"] != 2:
        sys.exit(f"FAIL: the MPI run reports {rep['ranks']} ranks, expected 2")
    if read(os.path.join(ranks, "runs.csv")) != read(os.path.join(threads, "runs.csv")):
        sys.exit("FAIL: runs.csv of 2 MPI ranks differs from the 2-thread run's")
    print("ok: 2 MPI ranks wrote the runs.csv of the 2-thread run")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ismc", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--mpiexec")
    ap.add_argument("mode", choices=["interrupted", "mpi"])
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="ismc-sweep-cli-")
    try:
        (interrupted if a.mode == "interrupted" else mpi)(a, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()

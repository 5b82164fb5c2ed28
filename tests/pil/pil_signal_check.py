#!/usr/bin/python3
"""`ismc pil --qemu` under SIGINT, SIGTERM, SIGHUP and SIGKILL at seeded random moments (docs/pil.md, "Signals").

Each case starts the 6R tracking run in QEMU with a private TMPDIR, sends the signal after a delay drawn from
a fixed seed (0 to 2.5 s: from the emulator's start-up to well inside the run; and 0 to 0.3 s for two early
rounds of SIGTERM and SIGKILL, into the start-up), and checks:
  - the program ends as the signal would (killed by it), within a bound that only catches a hang;
  - no process it started survives: every process whose command line names the private TMPDIR (QEMU's
    socket path lies in it) is gone;
  - no output file was written (trajectory.csv, summary.json);
  - SIGINT, SIGTERM, SIGHUP: the private TMPDIR is empty (the emulator's folder removed).
SIGKILL cannot be handled: a folder it leaves (only while the emulator starts) is removed by the next start,
which the last step checks: one short complete run in the same TMPDIR, with a folder named for an ended
process (removed) and one named for this running script (kept) planted before it.
Exit 77 (skipped) without qemu-system-arm; the image must exist when QEMU does.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def processes_naming(text):
    """PIDs of the processes whose command line contains text."""
    found = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode("utf-8", "replace")
        except OSError:
            continue
        if text in cmd and int(d) != os.getpid():
            found.append((int(d), cmd))
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ismc", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--seed", type=int, default=14)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--firmware-dir", action="append", default=[],
                    help="a folder that may hold ismc-mps2.elf (the first that does is used; given in the order to try)")
    a = ap.parse_args()
    if shutil.which("qemu-system-arm") is None:
        print("no qemu-system-arm: skipped")
        return 77
    scenario = os.path.join(a.source, "examples", "iust6r_track.yaml")
    # The image: the first of the given folders that holds one (the sanitizer tree has none of its own: `make
    # firmware` builds it beside the Release tree); without any, ismc's default.
    images = [os.path.join(d, "ismc-mps2.elf") for d in a.firmware_dir]
    images = [i for i in images if os.path.isfile(i)]
    elf = ["--elf", images[0]] if images else []
    rng = random.Random(a.seed)
    work = tempfile.mkdtemp(prefix="ismc_pil_signal_")
    tmp = os.path.join(work, "tmp")
    os.mkdir(tmp)
    env = dict(os.environ, TMPDIR=tmp)
    failures = []
    killed_leftover = 0
    try:
        cases = [(sig, r, 2.5) for r in range(a.rounds) for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGKILL)]
        # Early ones too, into the emulator's start-up (while its folder exists).
        cases += [(sig, a.rounds + r, 0.3) for r in range(2) for sig in (signal.SIGTERM, signal.SIGKILL)]
        for sig, r, latest in cases:
            name = f"{sig.name}_{r}"
            out = os.path.join(work, name)
            delay = rng.uniform(0.0, latest)
            p = subprocess.Popen([a.ismc, "pil", scenario, "--qemu", "--set", "sim.duration=3", "--out", out] + elf,
                                 env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            time.sleep(delay)
            if p.poll() is not None:
                failures.append(f"{name}: ended before the signal (exit {p.returncode}): {p.stderr.read().decode()[-400:]}")
                continue
            t0 = time.monotonic()
            p.send_signal(sig)
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
                failures.append(f"{name}: still running 10 s after the signal")
            stopped = time.monotonic() - t0
            err = p.stderr.read().decode()
            if p.returncode != -sig:
                failures.append(f"{name}: exit {p.returncode}, expected killed by {sig.name}: {err[-400:]}")
            survivors = processes_naming(tmp)
            for _ in range(40):
                if not survivors:
                    break
                time.sleep(0.05)
                survivors = processes_naming(tmp)
            if survivors:
                failures.append(f"{name}: processes outlive the command: {survivors}")
                for pid, _ in survivors:
                    os.kill(pid, signal.SIGKILL)
            written = [f for f in ("trajectory.csv", "summary.json") if os.path.exists(os.path.join(out, f))]
            if written:
                failures.append(f"{name}: wrote {written}")
            left = os.listdir(tmp)
            if left and sig != signal.SIGKILL:
                failures.append(f"{name}: left {left} in TMPDIR")
            if left and sig == signal.SIGKILL:
                killed_leftover += len(left)
            print(f"{name}: signal after {delay:.3f} s, ended after {stopped:.3f} s, exit {p.returncode}, "
                  f"survivors {len(survivors)}, TMPDIR entries {len(left)}")
        # The next start removes what a SIGKILL left: here also a folder named for a process that has ended
        # (as a SIGKILL in the emulator's start-up leaves one), and keeps one of a process that still runs.
        gone = subprocess.Popen(["true"])
        gone.wait()
        os.mkdir(os.path.join(tmp, f"ismc-pil-{gone.pid}-Stale1"))
        alive = os.path.join(tmp, f"ismc-pil-{os.getpid()}-Alive1")
        os.mkdir(alive)
        done = subprocess.run([a.ismc, "pil", scenario, "--qemu", "--set", "sim.duration=0.01", "--out",
                               os.path.join(work, "after")] + elf, env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, timeout=120)
        if done.returncode != 0:
            failures.append(f"the run after the signals: exit {done.returncode}: {done.stderr.decode()[-400:]}")
        left = os.listdir(tmp)
        if left != [os.path.basename(alive)]:
            failures.append(f"after the next start TMPDIR holds {left}, expected only {os.path.basename(alive)}")
        os.rmdir(alive)
        left = os.listdir(tmp)
        print(f"SIGKILL left {killed_leftover} folder(s); after the next start TMPDIR holds {len(left)}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

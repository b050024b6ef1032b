#!/usr/bin/env python3
"""The editor's binds against the command line's, side by side, under Xvfb.

For each METHOD: RUNS times `cagedeform deform --stats` (its bind_s), and RUNS
editor sessions on MESH and CAGE, each timing its start-up bind and REBINDS
Ctrl+B rebinds. The editor's figures are the frame log's last_bind_s (the
bind's own seconds on its worker), read with no state file, and the keys go
through one xdotool process started before the first, so that neither a
snapshot's writing nor a process's start-up shares the cores with the bind
being timed. Prints the medians and the ratios to the command line's median.

usage: editor_binds.py BIN MESH CAGE [--methods mvc,green,harmonic] [--grid 64] [--runs 3] [--rebinds 6]
                       [--display :97]
"""
import argparse, os, statistics, subprocess, sys, time, json

ap = argparse.ArgumentParser()
ap.add_argument("bin"); ap.add_argument("mesh"); ap.add_argument("cage")
ap.add_argument("--methods", default="mvc,green,harmonic")
ap.add_argument("--grid", type=int, default=64)
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--rebinds", type=int, default=6)
ap.add_argument("--display", default=":97")
a = ap.parse_args()
a.bin, a.mesh, a.cage = (os.path.abspath(p) for p in (a.bin, a.mesh, a.cage))

xvfb = None
if subprocess.call(["xdpyinfo", "-display", a.display], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) != 0:
    xvfb = subprocess.Popen(["Xvfb", a.display, "-screen", "0", "1280x800x24"], stderr=subprocess.DEVNULL)
    time.sleep(1.0)


def cli_bind(method):
    out = subprocess.run([a.bin, "deform", "--mesh", a.mesh, "--cage", a.cage, "--method", method, "--grid",
                          str(a.grid), "--stats"], capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])["bind_s"]


def binds_in_log(path):
    """Each bind's seconds (last_bind_s) from the frame log, in order: read where binds_done goes up."""
    seen, done = [], 0
    for line in open(path):
        f = line.split()
        if not f or f[0].startswith("#") or len(f) < 17: continue
        if int(f[16]) > done:
            done = int(f[16])
            seen.append(float(f[14]))
    return seen


def editor_binds(method, run):
    work = f"/tmp/edbinds_{os.getpid()}_{method}_{run}"
    os.makedirs(work + "/config", exist_ok=True)
    env = dict(os.environ, DISPLAY=a.display, XDG_CONFIG_HOME=work + "/config", CAGEDEFORM_STATE_DIR=work + "/state")
    log = work + "/frames.txt"
    xdo = subprocess.Popen(["xdotool", "-"], stdin=subprocess.PIPE, env=env, text=True)
    ed = subprocess.Popen([a.bin, a.mesh, a.cage, "--method", method, "--grid", str(a.grid), "--frame-log", log],
                          env=env, cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def wait_for(n, timeout=60):
        t0 = time.time()
        while time.time() - t0 < timeout:
            try:
                if len(binds_in_log(log)) >= n: return True
            except FileNotFoundError:
                pass
            time.sleep(0.05)
        return False

    ok = wait_for(1)
    time.sleep(1.5)  # the outside count after the first bind, and the settling frames
    for k in range(a.rebinds):
        if not ok: break
        xdo.stdin.write("key ctrl+b\n"); xdo.stdin.flush()
        ok = wait_for(k + 2)
        time.sleep(0.6)
    xdo.stdin.close(); xdo.wait()
    ed.terminate(); ed.wait()
    b = binds_in_log(log)
    if len(b) < a.rebinds + 1:
        sys.exit(f"editor_binds.py: {method} run {run}: the editor logged {len(b)} binds, not {a.rebinds + 1}")
    return b[0], b[1:]


for method in a.methods.split(","):
    cli, start, rebinds = [], [], []
    for r in range(a.runs):  # interleaved, so that both see the same machine
        cli.append(cli_bind(method))
        s, rb = editor_binds(method, r)
        start.append(s); rebinds += rb
    c = statistics.median(cli)
    print(json.dumps({"method": method, "cli_bind_s": [round(x, 4) for x in cli],
                      "startup_bind_s": [round(x, 4) for x in start], "rebind_s": [round(x, 4) for x in rebinds]}))
    print(f"{method}: command line {c:.3f} s; editor start-up {statistics.median(start):.3f} s "
          f"({statistics.median(start) / c:.2f}x), rebinds {statistics.median(rebinds):.3f} s "
          f"({statistics.median(rebinds) / c:.2f}x; {min(rebinds) / c:.2f}-{max(rebinds) / c:.2f}x)")
if xvfb: xvfb.terminate()

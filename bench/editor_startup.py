#!/usr/bin/env python3
"""Editor start-up under Xvfb: seconds from launching the editor on MESH and
CAGE to its first state snapshot and to the mesh bound, and the bind's own
seconds (the state file's bind_seconds), RUNS times.

--busy N keeps N busy loops running beside the editor, in the script's session
(as a build started from the same terminal), or with --busy-setsid each in a
session of its own (as one started elsewhere).

usage: editor_startup.py BIN MESH CAGE METHOD [--runs N] [--display :N] [--busy N [--busy-setsid]]
"""
import argparse, json, os, subprocess, time

ap = argparse.ArgumentParser()
ap.add_argument("bin"); ap.add_argument("mesh"); ap.add_argument("cage"); ap.add_argument("method")
ap.add_argument("--runs", type=int, default=3)
ap.add_argument("--display", default=":97")
ap.add_argument("--busy", type=int, default=0)
ap.add_argument("--busy-setsid", action="store_true")
a = ap.parse_args()
a.bin, a.mesh, a.cage = (os.path.abspath(p) for p in (a.bin, a.mesh, a.cage))  # the editor runs in its own folder

xvfb = None
if subprocess.call(["xdpyinfo", "-display", a.display], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) != 0:
    xvfb = subprocess.Popen(["Xvfb", a.display, "-screen", "0", "1280x800x24"], stderr=subprocess.DEVNULL)
    time.sleep(1.0)
busy = [subprocess.Popen(["python3", "-c", "while 1: pass"], start_new_session=a.busy_setsid) for _ in range(a.busy)]
time.sleep(0.5 if busy else 0.0)
for r in range(a.runs):
    work = f"/tmp/edstartup_{os.getpid()}_{r}"
    os.makedirs(work + "/config", exist_ok=True)
    env = dict(os.environ, DISPLAY=a.display, XDG_CONFIG_HOME=work + "/config", CAGEDEFORM_STATE_DIR=work + "/state")
    state = work + "/state.json"
    t0 = time.time()
    ed = subprocess.Popen([a.bin, a.mesh, a.cage, "--method", a.method, "--state-file", state], env=env, cwd=work,
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first = bound = None
    s = None
    while time.time() - t0 < 60:
        try:
            s = json.load(open(state))
        except Exception:
            s = None
        if s and first is None: first = time.time() - t0
        if s and s.get("bound") and s.get("binds_done", 0) >= 1:
            bound = time.time() - t0
            break
        time.sleep(0.01)
    ed.terminate(); ed.wait()
    print(json.dumps({"method": a.method, "run": r, "first_state_s": round(first or -1, 3),
                      "bound_s": round(bound or -1, 3), "bind_seconds": s.get("bind_seconds") if s else None,
                      "bind_waited": s.get("bind_waited") if s else None}))
for b in busy: b.kill()
if xvfb: xvfb.terminate()

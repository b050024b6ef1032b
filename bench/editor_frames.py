#!/usr/bin/env python3
"""Editor frame timings under Xvfb (llvmpipe): the bind's length and the worst
frame while it runs, then the frames of a drag of one cage vertex with the
gizmo, then the CPU the editor uses while idle. Reads the editor's
--frame-log (one line a frame: index interval_ms work_ms bind_running
load_running retiring [wait_ms]) and --state-file.

With --make-cage, once the first bind is done the script clicks "Make cage"
instead: it reports the seconds from the click until the automatic cage is
bound, to set beside the command line's `cage --stats` seconds plus
`deform --stats` bind_s.

The drag's moves are one xdotool script (one process, as a mouse is);
--xdotool-per-move starts an xdotool process for each move instead, whose
start-up takes CPU beside the frames it times.

usage: editor_frames.py BIN MESH CAGE METHOD [--grid N] [--display :N] [--make-cage] [--xdotool-per-move]
"""
import json, os, subprocess, sys, time, statistics, argparse

ap = argparse.ArgumentParser()
ap.add_argument("bin"); ap.add_argument("mesh"); ap.add_argument("cage"); ap.add_argument("method")
ap.add_argument("--grid", type=int, default=0)
ap.add_argument("--display", default=":97")
ap.add_argument("--moves", type=int, default=60)
ap.add_argument("--make-cage", action="store_true")
ap.add_argument("--xdotool-per-move", action="store_true")
a = ap.parse_args()

work = f"/tmp/edframes_{os.getpid()}"
os.makedirs(work + "/config", exist_ok=True)
env = dict(os.environ, DISPLAY=a.display, XDG_CONFIG_HOME=work + "/config", CAGEDEFORM_STATE_DIR=work + "/state")
xvfb = None
if subprocess.call(["xdpyinfo", "-display", a.display], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) != 0:
    xvfb = subprocess.Popen(["Xvfb", a.display, "-screen", "0", "1280x800x24"], stderr=subprocess.DEVNULL)
    time.sleep(1.0)
log, state = work + "/frames.txt", work + "/state.json"
args = [a.bin, a.mesh, a.cage, "--method", a.method, "--frame-log", log, "--state-file", state]
if a.grid: args += ["--grid", str(a.grid)]
ed = subprocess.Popen(args, env=env, cwd=work, stdout=open(work + "/out.txt", "w"), stderr=subprocess.STDOUT)

def st():
    try:
        return json.load(open(state))
    except Exception:
        return None

def xdo(*cmd):
    subprocess.check_call(["xdotool", *map(str, cmd)], env=env)

def frames():
    out = []
    for line in open(log):
        if line.startswith("#") or not line.strip(): continue
        f = line.split()
        out.append((int(f[0]), float(f[1]), float(f[2]), int(f[3]), int(f[4]), float(f[6]) if len(f) > 6 else 0.0))
    return out

def wait(pred, timeout, what):
    t0 = time.time()
    while time.time() - t0 < timeout:
        s = st()
        if s and pred(s): return s
        time.sleep(0.05)
    raise SystemExit("timed out: " + what)

s = wait(lambda s: s.get("bound") and not s.get("bind_running"), 600, "bound")
time.sleep(1.0)
if a.make_cage:
    s = wait(lambda s: s.get("auto_cage", {}).get("button", [0, 0])[1] > 0, 30, "the Make cage button")
    b, (wx, wy) = s["auto_cage"]["button"], s["window_pos"]
    xdo("mousemove", int(wx + b[0]), int(wy + b[1])); time.sleep(0.3)
    t0 = time.time()
    xdo("click", 1)
    s = wait(lambda s: s.get("bound") and not s.get("bind_running") and not s["auto_cage"]["running"]
             and s.get("control_source", "").startswith("automatic cage"), 600, "the automatic cage bound")
    res = {"make_cage_and_bind_s": round(time.time() - t0, 3), "editor_bind_s_state": s.get("bind_seconds"),
           "method": s.get("method"), "cage": s.get("control_source"), "status": s.get("status_bar")}
    ed.terminate(); ed.wait()
    if xvfb: xvfb.terminate(); xvfb.wait()
    print(json.dumps(res))
    sys.exit(0)
fr = frames()
bind = [f for f in fr if f[3] and not f[4]]
bind_s = sum(f[1] for f in bind) / 1000.0
# a frame's own time: its interval less the time it slept waiting for events
during = [f[1] - f[5] for f in bind[3:]]
res = {"method": a.method, "editor_bind_s": round(bind_s, 3), "bind_frames": len(bind),
       "worst_frame_during_bind_ms": round(max(during), 1) if during else None,
       "editor_bind_s_state": s.get("bind_seconds")}

# drag: select the most isolated vertex, drag the gizmo's x arrow
scr = s["control"]["screen"]; vp = s["viewport"]; n = len(scr) // 3
best, bd = -1, -1
for i in range(n):
    x, y = scr[3*i], scr[3*i+1]
    if not (vp[0]+60 < x < vp[0]+vp[2]-60 and vp[1]+60 < y < vp[1]+vp[3]-60): continue
    d = min((((scr[3*j]-x)**2 + (scr[3*j+1]-y)**2) ** 0.5 for j in range(n) if j != i), default=1e9)
    if d > bd: best, bd = i, d
wx, wy = s["window_pos"]
xdo("mousemove", int(wx + scr[3*best]), int(wy + scr[3*best+1])); time.sleep(0.3)
xdo("click", 1)
s = wait(lambda s: s["control"]["selected"] == [best] and "gizmo" in s, 10, "selected")
c, tip = s["gizmo"]["centre"], s["gizmo"]["tips"][0]
gx, gy = wx + c[0] + 0.7 * (tip[0]-c[0]), wy + c[1] + 0.7 * (tip[1]-c[1])
xdo("mousemove", int(gx), int(gy)); time.sleep(0.3)
first = len(frames())
xdo("mousedown", 1); time.sleep(0.2)
t0 = time.time()
moves = [(int(gx + 40 * (1 + (k % 20) / 10.0)), int(gy + 25 * ((k // 20) % 2))) for k in range(a.moves)]
if a.xdotool_per_move:
    for x, y in moves:
        xdo("mousemove", x, y)
        time.sleep(0.02)
else:
    script = work + "/drag.xdo"
    with open(script, "w") as f:
        for x, y in moves: f.write(f"mousemove {x} {y}\nsleep 0.02\n")
    xdo(script)
xdo("mouseup", 1)
time.sleep(0.5)
fr = frames()[first + 3:]
drag = [f[1] - f[5] for f in fr if f[1] - f[5] > 0][: a.moves]
res.update({"drag_frames": len(drag), "drag_median_ms": round(statistics.median(drag), 1),
            "drag_worst_ms": round(max(drag), 1)})
# idle CPU: 5 s of nothing
s = st()
pid = ed.pid
def cpu():
    f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")
time.sleep(2.0)
c0, t0 = cpu(), time.time()
time.sleep(5.0)
res["idle_cpu_percent"] = round(100 * (cpu() - c0) / (time.time() - t0), 1)
res["status"] = s.get("status_bar")
# a rebind once the editor has settled (Ctrl+B, the same rest control): the
# bind a user waits for after changing a parameter, without start-up's frames
done0 = st().get("binds_done", 0)
xdo("key", "ctrl+b")
s = wait(lambda s: s.get("binds_done", 0) > done0 and not s.get("bind_running"), 120, "rebound")
res["rebind_s_state"] = s.get("bind_seconds")
ed.terminate(); ed.wait()
if xvfb: xvfb.terminate(); xvfb.wait()
print(json.dumps(res))

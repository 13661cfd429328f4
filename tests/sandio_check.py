"""sandio_check.py TOP_SRCDIR PAIR_DIR CAKE_DIR VERSION — TAP checks of
reports/sandio.py against the files sand wrote into the two run
directories (tests/test-sandio.sh makes them), each file also read here
with the csv module alone, and against small files written here."""
import csv
import math
import os
import sys
import tempfile

top, chain, cake, version = sys.argv[1:5]
sys.path.insert(0, os.path.join(top, "reports"))
import sandio  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tap import done, ok  # noqa: E402


def plain(path):
    """(comment lines, column names, rows as strings) with the csv module."""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    head = [l for l in lines if l.startswith("#")]
    rows = list(csv.reader(l for l in lines if not l.startswith("#")))
    return head, rows[0], [r for r in rows[1:] if r]


def same(t, path):
    """The Table holds the file's columns, in order, and its numbers."""
    _, cols, rows = plain(path)
    if t.columns != cols or len(t) != len(rows):
        return False
    for j, c in enumerate(cols):
        for r, v in zip(rows, t[c]):
            try:
                x = float(r[j])
            except ValueError:
                if v != r[j]:
                    return False
                continue
            if not (x == v or (math.isnan(x) and math.isnan(v))):
                return False
    return True


def run_id(d):
    with open(os.path.join(d, "manifest.txt")) as f:
        return f.readline().split("run ")[1].split()[0]


expect_units = {"time_s": "s", "E_total_erg": "erg", "F_wall1_dyn": "dyn", "contacts": "",
                "energy_erg": "erg", "kind": "", "x0_cm": "cm", "speed_cm_s": "cm/s", "slope_cm_s": "cm/s",
                "threshold_delta0": "delta0", "pressure_Pa": "Pa", "force_dyn": "dyn", "travel_cm": "cm",
                "filling_factor": ""}
for d, name in [(chain, "series.csv"), (chain, "response.csv"), (chain, "soundspeed.csv"),
                (cake, "series.csv"), (cake, "events.csv"), (cake, "compression.csv")]:
    path = os.path.join(d, name)
    t = sandio.read_csv(path)
    head, _, _ = plain(path)
    ok(same(t, path), "%s/%s: %d columns in order, %d rows, the file's numbers"
       % (os.path.basename(d), name, len(t.columns), len(t)))
    units = {c: u for c, u in expect_units.items() if c in t.units}
    ok(units and all(t.units[c] == u for c, u in units.items()),
       "%s/%s: units from the names (%s)" % (os.path.basename(d), name,
                                             ", ".join("%s %s" % (c, u or "-") for c, u in units.items())))
    ok(t.meta.get("sand") == version and t.meta.get("run") == run_id(d) and t.meta.get("scene")
       and t.meta.get("units", "").startswith("cgs") and len(t.meta) + len(t.notes) == len(head) + 1,   # the first line: sand, what
       "%s/%s: header: sand %s, run %s, scene %s; %d notes" % (os.path.basename(d), name, t.meta.get("sand"),
                                                           t.meta.get("run"), t.meta.get("scene"), len(t.notes)))
ev = sandio.read_csv(os.path.join(cake, "events.csv"))
ok(len(ev) > 0 and ev["kind"].dtype == object and set(ev["kind"]) <= {"made", "broken", "roll", "slide", "twist",
                                                                      "asperity"}
   and ev["i"].dtype.kind == "f" and len(ev.notes) > 0 and not any(k.startswith("a slip") for k in ev.meta),
   "events.csv: kinds stay strings (%s), grains are numbers, the notes are not header keys"
   % ", ".join(sorted(set(ev["kind"]))))

frames = sandio.read_xyz(os.path.join(cake, "frames.xyz"))
with open(os.path.join(cake, "frames.xyz")) as f:
    lines = f.read().splitlines()
k, raw = 0, []
while k < len(lines):
    m = int(lines[k])
    raw.append((lines[k + 1], [[float(x) for x in l.split()] for l in lines[k + 2:k + 2 + m]]))
    k += 2 + m
good = len(frames) == len(raw) > 1
for fr, (comment, rows) in zip(frames, raw):
    good &= (fr["pos"].shape == (len(rows), 3) and fr["id"].dtype.kind == "i"
             and fr.info["Time"] == float(comment.split("Time=")[1].split()[0])
             and all(list(fr["pos"][i]) == r[2:5] and list(fr["velo"][i]) == r[5:8]
                     and list(fr["omega"][i]) == r[8:11] and fr["radius"][i] == r[1] and fr["id"][i] == r[0]
                     for i, r in enumerate(rows)))
ok(good, "frames.xyz: %d frames, their times, ids, radii, positions, velocities, spins" % len(frames))
f0 = frames[0]
ok(f0.units == {"id": "", "radius": "cm", "pos": "cm", "velo": "cm/s", "omega": "rad/s", "Time": "s"}
   and f0.info["run"] == run_id(cake) and f0.info["version"] == version,
   "frames.xyz: units %s, run and version from the comment line" % f0.units)

# What the runs above do not show: escaped header values, NaN, m/s.
with tempfile.TemporaryDirectory() as tmp:
    p = os.path.join(tmp, "x.csv")
    with open(p, "w") as f:
        f.write("# sand 9.9: a test\n# scene: a\\nb \\\"q\\\" \\x01\\\\z\n# source: s\n"
                "radius_um,v_crit_m_s,note\n0.6,nan,x\n0.25,1.9,y\n")
    t = sandio.read_csv(p)
    ok(t.meta == {"sand": "9.9", "what": "a test", "scene": 'a\nb "q" \x01\\z', "source": "s"}
       and t.units["v_crit_m_s"] == "m/s" and t.units["radius_um"] == "um"
       and math.isnan(t["v_crit_m_s"][0]) and t["v_crit_m_s"][1] == 1.9 and list(t["note"]) == ["x", "y"],
       "escaped header values come back as written, nan is NaN, v_crit_m_s is in m/s")
done()

"""sandio — read sand's outputs into numpy arrays, with their header.

    import sandio
    s = sandio.read_csv("sand-out/chain50/series.csv")
    s["time_s"], s["E_total_erg"], s.meta["scene"], s.units["E_total_erg"]
    frames = sandio.read_xyz("sand-out/cake-compress/frames.xyz")
    frames[-1]["pos"], frames[-1].info["Time"], frames[-1].units["velo"]

Every CSV sand writes (series, events, response, soundspeed, compression,
and the validation's results) starts with '# key: value' lines (the
first '# sand VERSION: what the file holds'; other comment lines, such as
events.csv's notes, go to .notes), then one row of column names whose
suffix gives the unit (time_s, force_dyn, pressure_Pa, speed_cm_s,
v_crit_m_s), then rows. Numbers are read as floats, 'nan' as NaN; a
column that is not numeric (events.csv's kind) stays strings. Header
values are unescaped as sand escapes them (\\n, \\t, \\r, \\xHH, \\\\).
tests/test-sandio.sh checks this module against sand's own outputs.
"""
import csv
import re

import numpy as np

# Column-name suffixes and their units, the longest first (speed_cm_s is
# cm/s, v_crit_m_s m/s, time_s s).
_UNITS = sorted([("_cm_s", "cm/s"), ("_m_s", "m/s"), ("_rad_s", "rad/s"), ("_cm2", "cm^2"), ("_cm", "cm"),
                 ("_s", "s"), ("_dyn", "dyn"), ("_erg", "erg"), ("_Pa", "Pa"), ("_delta0", "delta0"),
                 ("_um", "um"), ("_nm", "nm")], key=lambda su: -len(su[0]))


def unit_of(column):
    """The unit a column name's suffix gives ('' for a pure number)."""
    for suffix, unit in _UNITS:
        if column.endswith(suffix):
            return unit
    return ""


def unescape(s):
    """A header value as it was before sand escaped it (src/output.c)."""
    if "\\" not in s:
        return s
    out, k = [], 0
    while k < len(s):
        c = s[k]
        if c == "\\" and k + 1 < len(s):
            n = s[k + 1]
            if n in "ntr\\\"":
                out.append({"n": "\n", "t": "\t", "r": "\r"}.get(n, n))
                k += 2
                continue
            if n == "x" and re.match(r"[0-9a-fA-F]{2}", s[k + 2:k + 4]):
                out.append(chr(int(s[k + 2:k + 4], 16)))
                k += 4
                continue
        out.append(c)
        k += 1
    return "".join(out)


class Table(dict):
    """Columns by name (numpy arrays) plus .meta (the '# key: value'
    header lines; the first, '# sand VERSION: what', as 'sand' and
    'what'), .notes (the other comment lines), .units (by column) and
    .columns (in file order)."""

    def __init__(self):
        super().__init__()
        self.meta, self.units, self.columns, self.notes = {}, {}, [], []

    def __len__(self):
        return len(self[self.columns[0]]) if self.columns else 0


def read_csv(path):
    """A sand CSV file as a Table."""
    t = Table()
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines) and lines[k].startswith("#"):
        body = lines[k][1:].strip()
        m = re.match(r"sand (\S+?): (.*)", body)
        kv = re.match(r"(\w+): ?(.*)", body)
        if k == 0 and m:
            t.meta["sand"], t.meta["what"] = m.group(1), unescape(m.group(2))
        elif kv and kv.group(1) not in t.meta:
            t.meta[kv.group(1)] = unescape(kv.group(2))
        else:
            t.notes.append(body)
        k += 1
    rows = list(csv.reader(lines[k:]))
    if not rows:
        raise ValueError("%s: no column names" % path)
    t.columns = rows[0]
    data = [r for r in rows[1:] if r]
    for j, name in enumerate(t.columns):
        col = [r[j] if j < len(r) else "" for r in data]
        try:
            t[name] = np.array([float(x) if x != "" else np.nan for x in col])
        except ValueError:
            t[name] = np.array(col, dtype=object)
        t.units[name] = unit_of(name)
    return t


class Frame(dict):
    """One extended-XYZ frame: arrays id, radius, pos (n x 3), velo,
    omega; .info holds the comment line's keys (Time as a float), .units
    the unit of each array and of Time (from its units="cgs: ..." key)."""

    def __init__(self):
        super().__init__()
        self.info, self.units = {}, {}


# sand's frames say units="cgs: cm cm/s rad/s s": length, velocity,
# angular velocity, time.
_XYZ_UNITS = {"id": "", "radius": 0, "pos": 0, "velo": 1, "omega": 2, "Time": 3}


def _comment(line):
    info = {}
    for m in re.finditer(r'(\w+)=("((?:[^"\\]|\\.)*)"|\S+)', line):
        info[m.group(1)] = unescape(m.group(3)) if m.group(3) is not None else m.group(2)
    if "Time" in info:
        info["Time"] = float(info["Time"])
    return info


def read_xyz(path):
    """Every frame of an extended XYZ file sand wrote, as a list of Frames."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        if not lines[k].strip():
            k += 1
            continue
        n = int(lines[k])
        fr = Frame()
        fr.info = _comment(lines[k + 1])
        props = fr.info.get("Properties", "id:I:1:radius:R:1:pos:R:3:velo:R:3:omega:R:3").split(":")
        a = np.array([l.split() for l in lines[k + 2:k + 2 + n]], dtype=float).reshape(n, -1)
        c = 0
        for name, _, width in zip(props[0::3], props[1::3], props[2::3]):
            w = int(width)
            fr[name] = a[:, c] if w == 1 else a[:, c:c + w]
            c += w
        if "id" in fr:
            fr["id"] = fr["id"].astype(int)
        units = fr.info.get("units", "").split(":", 1)[-1].split()
        for name, which in _XYZ_UNITS.items():
            if name in fr or name in fr.info:
                fr.units[name] = which if isinstance(which, str) else (units[which] if which < len(units) else "")
        frames.append(fr)
        k += 2 + n
    return frames

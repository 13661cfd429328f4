"""tap.py — the TAP lines of the Python checks (tests/*_check.py): each
check numbered as it runs, the plan printed last, exit 1 if one failed."""
import sys

_n = 0
_failed = 0


def ok(cond, what):
    global _n, _failed
    _n += 1
    if not cond:
        _failed += 1
    print(("ok" if cond else "not ok") + " %d - %s" % (_n, what))


def skip(what, why):
    global _n
    _n += 1
    print("ok %d - %s # SKIP %s" % (_n, what, why))


def done():
    print("1..%d" % _n)
    sys.exit(1 if _failed else 0)

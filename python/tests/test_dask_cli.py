"""The Dask CLI takes `guideway sweep`'s options: the same names, defaults and help text as
`guideway sweep --help` prints (the Rust `SweepArgs` is the one definition)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from guideway_dask import cli  # noqa: E402

# Options only one side has, or that mean something else on the other.
DASK_ONLY = {"--scheduler", "--guideway", "--retries", "--help"}
OWN_MEANING = {"--jobs", "--quiet"}


def guideway_options(binary: str) -> dict:
    """`--long` -> (takes a value, default or None, help) from `guideway sweep --help`."""
    text = subprocess.run([binary, "sweep", "--help"], check=True, capture_output=True,
                          text=True).stdout
    opts = {}
    for line in text.split("Options:", 1)[1].splitlines():
        m = re.match(r"^\s+(?:-\w, )?(--[\w-]+)( <\w+>)?\s*(.*)$", line)
        if not m:
            continue
        name, value, help_ = m.group(1), bool(m.group(2)), m.group(3).strip()
        d = re.search(r"\s*\[default: ([^\]]*)\]$", help_)
        default = d.group(1) if d else None
        if d:
            help_ = help_[: d.start()].strip()
        opts[name] = (value, default, help_)
    return opts


def dask_options() -> dict:
    sub = cli.parser()._subparsers._group_actions[0].choices["sweep"]
    opts = {}
    for a in sub._actions:
        longs = [o for o in a.option_strings if o.startswith("--")]
        if not longs:
            continue
        default = a.default if a.default not in (None, [], False) else None
        opts[longs[0]] = (a.nargs != 0, None if default is None else str(default), a.help or "",
                          a.required)
    return opts


def test_dask_sweep_takes_guideway_sweeps_options_with_its_help(guideway_bin):
    g = guideway_options(guideway_bin)
    d = dask_options()
    shared = set(g) - set(cli.LOCAL_ONLY) - DASK_ONLY
    assert shared - set(d) == set(), "guideway sweep options the Dask CLI lacks"
    assert set(d) - shared - DASK_ONLY == set(), "Dask CLI options guideway sweep lacks"
    for name in sorted(shared - OWN_MEANING):
        value, default, help_ = g[name]
        dv, ddefault, dhelp, _ = d[name]
        assert (dv, ddefault, dhelp) == (value, default, help_), name
    assert d["--metric"][3], "--metric is required, as for guideway sweep"
    # The positional model argument, on both sides.
    sub = cli.parser()._subparsers._group_actions[0].choices["sweep"]
    assert [a.dest for a in sub._actions if not a.option_strings] == ["model"]
    assert "<MODEL>" in subprocess.run([guideway_bin, "sweep", "--help"], capture_output=True,
                                       text=True).stdout


def test_local_only_options_are_guideway_sweep_options(guideway_bin):
    # The list stays honest: each name it excludes exists on the Rust side.
    g = guideway_options(guideway_bin)
    for name in cli.LOCAL_ONLY:
        assert name in g, name

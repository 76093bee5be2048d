"""Every command block in the README files runs as written, on a fresh clone.

The test clones the repository's committed HEAD into a temporary directory (so an untracked file
the developer has cannot make a command pass), gives the clone a copy of this checkout's compiled
`target/release` (so `cargo build --release` in a block only recompiles guideway itself, for the
clone's path) and this checkout's `.venv` (made by scripts/lib/env.sh from tests/requirements.txt),
then runs every fenced ```sh block of the files below with `bash -euo pipefail`, in order, in the
clone's root. A block fails the test if any of its commands fails.

Skipped, and only these:
- a block preceded by a line `<!-- readme-test: skip (REASON) -->`; the README uses it only for
  commands that need machines this test does not have (a Dask cluster);
- the line `scripts/test` (this suite is what it runs).

Afterwards nothing may have appeared in the clone outside runs/, target/, .venv and .pytest_cache (commands write
their output under runs/, never into the repository).
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
FILES = ["README.md", "python/README.md", "examples/studies/README.md", "examples/cosim/README.md"]
SKIP = re.compile(r"<!--\s*readme-test:\s*skip\s*\((.+?)\)\s*-->")
# .pytest_cache: written by the python/README.md test command, ignored by git like target/.
ALLOWED_OUTPUT = ("runs/", "target/", ".venv", ".pytest_cache/")


def blocks(path: Path):
    """(line number, text, skip reason or None) of every ```sh block in a Markdown file."""
    lines = path.read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        if lines[i].strip() == "```sh":
            start = i + 1
            j = start
            while lines[j].strip() != "```":
                j += 1
            reason = None
            k = i - 1
            while k >= 0 and not lines[k].strip():
                k -= 1
            m = SKIP.search(lines[k]) if k >= 0 else None
            if m:
                reason = m.group(1)
            out.append((start + 1, "\n".join(lines[start:j]), reason))
            i = j
        i += 1
    return out


ALL = [(f, line, text, reason) for f in FILES for (line, text, reason) in blocks(REPO / f)]


def test_every_readme_names_its_commands_in_sh_blocks():
    # A command block written as a bare ``` fence (or an indented block) would escape this test.
    for f in FILES:
        text = (REPO / f).read_text()
        bare = [n + 1 for n, l in enumerate(text.splitlines()) if l.strip() == "```"]
        opened = sum(1 for l in text.splitlines() if l.strip().startswith("```") and l.strip() != "```")
        assert len(bare) == opened, f"{f}: a code fence without a language (lines {bare})"
        for n, l in enumerate(text.splitlines()):
            assert not re.match(r"^ {4}(guideway|python|\.venv|target/|scripts/|cargo) ", l), (
                f"{f}:{n + 1}: an indented command block; use ```sh so that the README test runs it"
            )
    assert len(ALL) >= 8


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    root = tmp_path_factory.mktemp("readme") / "guideway"
    subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", str(REPO), str(root)], check=True)
    # Only the compiled release tree: incremental caches and old test binaries are not needed.
    (root / "target").mkdir()
    shutil.copytree(REPO / "target" / "release", root / "target" / "release", symlinks=True,
                    ignore=shutil.ignore_patterns("incremental", "*.log"))
    os.symlink(REPO / ".venv", root / ".venv")
    yield root
    shutil.rmtree(root, ignore_errors=True)


@pytest.mark.parametrize("f,line,text,reason", ALL, ids=[f"{f}:{line}" for f, line, _, _ in ALL])
def test_block_runs_as_written(clone, f, line, text, reason):
    if reason:
        pytest.skip(reason)
    script = "\n".join("true  # skipped: this suite" if l.strip().startswith("scripts/test") else l
                       for l in text.splitlines())
    env = {k: v for k, v in os.environ.items() if not k.startswith(("GUIDEWAY", "VIRTUAL_ENV"))}
    # A fresh user's PATH: no venv first (the README must say .venv/bin/python where it means it).
    env["PATH"] = ":".join(p for p in env.get("PATH", "").split(":") if ".venv" not in p)
    proc = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=clone, env=env,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, (
        f"{f}:{line}: block failed (exit {proc.returncode})\n--- block\n{text}\n"
        f"--- stdout (tail)\n{proc.stdout[-3000:]}\n--- stderr (tail)\n{proc.stderr[-3000:]}"
    )


def test_commands_write_nothing_into_the_repository(clone):
    # Runs after the blocks (pytest keeps file order): everything new is under runs/ or ignored
    # build and venv folders.
    status = subprocess.run(["git", "status", "--porcelain", "--ignored", "--untracked-files=all"],
                            cwd=clone, capture_output=True, text=True, check=True).stdout
    stray = [l[3:] for l in status.splitlines()
             if not l[3:].startswith(ALLOWED_OUTPUT) and "__pycache__" not in l]
    assert not stray, f"README commands wrote into the repository: {stray}"

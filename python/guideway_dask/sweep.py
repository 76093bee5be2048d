"""A `guideway sweep` whose cases run as Dask tasks.

The Rust binary stays the only place that knows the grid arithmetic and the number formatting:

1. ``guideway sweep ... --print-cases`` expands the grid (or reads the list file) and prints the
   cases as a ``--cases`` list, row k being case k, every value in the shortest form that reads
   back to the same f64. Python never parses or formats a parameter value: it passes the text on.
2. Each task writes its row (with the header) as a one-row list file in its own temporary
   directory and runs ``guideway sweep MODEL --cases row.csv --metric ... --jobs 1`` there. The
   binary builds and runs the case exactly as the local sweep does (same model value, same seed,
   same metrics) and writes a one-row cases.csv whose id column is 0; the task puts the case id
   back in and returns the row text.
3. The client gathers the rows by case id (a case that arrives twice, after a retry or a lost
   worker, is kept once; two different rows for one case are an error), sorts them and writes
   OUT/cases.csv: byte for byte the local sweep's file.

A case's row depends only on the model, its values and its seed, so a task can be run again at
any time: Dask's retries and its rescheduling of the tasks of a lost worker are safe.

The task runs the binary in the client's working directory, with the model path as given, so
that error messages (which name the model file) read as in a local run: the workers must see
the same files at the same paths (one machine, or a shared file system).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Dict, Iterable, List, Optional, Sequence, Tuple


class SweepError(RuntimeError):
    """A sweep cannot be set up or completed (bad arguments, a case the binary refused, ...)."""


@dataclasses.dataclass(frozen=True)
class SweepArgs:
    """The arguments of ``guideway sweep`` (same meaning, same spelling on the command line)."""

    model: str
    params: Tuple[str, ...] = ()
    cases: Optional[str] = None
    seeds: Optional[int] = None
    base_seed: int = 1
    metrics: Tuple[str, ...] = ()
    limits: Tuple[str, ...] = ()
    marks: Tuple[str, ...] = ()
    x_scale: Optional[float] = None
    x_label: Optional[str] = None
    out: str = "sweep"

    def case_args(self) -> List[str]:
        """The arguments that decide the cases and what is checked about them (no --out)."""
        a: List[str] = [self.model]
        for p in self.params:
            a += ["--param", p]
        if self.cases is not None:
            a += ["--cases", self.cases]
        if self.seeds is not None:
            a += ["--seeds", str(self.seeds), "--base-seed", str(self.base_seed)]
        for m in self.metrics:
            a += ["--metric", m]
        # Plot options do not change a row, but passing them lets the binary reject bad ones
        # before any case runs, as the local sweep would.
        for lim in self.limits:
            a += ["--limit", lim]
        for mk in self.marks:
            a += ["--mark", mk]
        if self.x_scale is not None:
            a += ["--x-scale", repr(self.x_scale)]
        if self.x_label is not None:
            a += ["--x-label", self.x_label]
        return a


@dataclasses.dataclass(frozen=True)
class CaseTask:
    """Everything one task needs: plain strings, so that it pickles small and hashes stably."""

    case: int
    list_header: str
    list_row: str
    binary: str
    cwd: str
    model: str
    metrics: Tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class CaseResult:
    """One case's cases.csv row (with its id, without the line end) and the header it came with."""

    case: int
    header: str
    row: str
    seconds: float
    #: "host pid" of the worker process that ran it.
    worker: str


@dataclasses.dataclass
class SweepResult:
    """What :func:`run_sweep` did."""

    total: int
    ran: int
    resumed: int
    ok: int
    failed: int
    wall_seconds: float
    cases_per_second: float
    workers: int
    files: List[Path]


def find_binary(explicit: Optional[str] = None) -> str:
    """The guideway binary: ``explicit``, else $GUIDEWAY, else this checkout's
    target/release/guideway, else ``guideway`` on PATH; as an absolute path."""
    candidates = [explicit, os.environ.get("GUIDEWAY")]
    repo = Path(__file__).resolve().parents[2]
    candidates.append(str(repo / "target" / "release" / "guideway"))
    candidates.append(shutil.which("guideway"))
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return str(Path(c).resolve())
    if explicit:
        raise SweepError(f"{explicit}: not an executable guideway binary")
    raise SweepError(
        "no guideway binary: build it with `cargo build --release`, or give --guideway PATH "
        "(or set GUIDEWAY)"
    )


def expand_cases(binary: str, args: SweepArgs, cwd: str) -> Tuple[str, List[str]]:
    """The sweep's cases as the binary expands them: the list header and one row per case
    (row k is case k), each exactly as printed by ``guideway sweep --print-cases``."""
    cmd = [binary, "sweep", *args.case_args(), "--print-cases"]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        msg = p.stderr.strip() or f"exit status {p.returncode}"
        if "--print-cases" in p.stderr and "unexpected argument" in p.stderr:
            msg += " (this guideway binary predates `sweep --print-cases`: rebuild it)"
        raise SweepError(msg)
    lines = p.stdout.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) < 2:
        raise SweepError(f"`guideway sweep --print-cases` printed no cases:\n{p.stdout}")
    return lines[0], lines[1:]


def run_case(task: CaseTask) -> CaseResult:
    """Run one case through the binary in a temporary directory of its own; returns its row.

    Raises :class:`SweepError` when the binary fails as a whole (a case that fails inside the
    simulation is not that: it is an ``error`` row, as in the local sweep)."""
    started = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"guideway-case{task.case}-") as tmp:
        lst = Path(tmp) / "case.csv"
        lst.write_text(f"{task.list_header}\n{task.list_row}\n")
        out = Path(tmp) / "out"
        cmd = [task.binary, "sweep", task.model, "--cases", str(lst)]
        for m in task.metrics:
            cmd += ["--metric", m]
        cmd += ["--out", str(out), "--jobs", "1", "--quiet"]
        p = subprocess.run(cmd, cwd=task.cwd, capture_output=True, text=True)
        if p.returncode != 0:
            raise SweepError(
                f"case {task.case}: `guideway sweep` failed: {p.stderr.strip() or p.returncode}"
            )
        # newline="" keeps the bytes: a quoted error message may hold line breaks.
        with open(out / "cases.csv", newline="") as f:
            text = f.read()
    header, sep, rest = text.partition("\n")
    if not sep or not rest.startswith("0,") or not rest.endswith("\n"):
        raise SweepError(f"case {task.case}: unexpected one-case cases.csv:\n{text}")
    return CaseResult(
        case=task.case,
        header=header,
        row=f"{task.case}{rest[1:-1]}",
        seconds=time.perf_counter() - started,
        worker=f"{os.uname().nodename} {os.getpid()}",
    )


def _remote_case(task: tuple) -> tuple:
    """What a Dask task runs: :func:`run_case` on a :class:`CaseTask` as a plain tuple, its
    result as one. Plain tuples and a module shipped by value (see :func:`run_sweep`): the
    workers need not have this package installed."""
    return dataclasses.astuple(run_case(CaseTask(*task)))


def assemble(header: str, total: int, results: Iterable[CaseResult]) -> str:
    """cases.csv from the rows of every case: deduplicated by case id, sorted by it.

    A case seen twice with the same row (a task that ran again) counts once; with different
    rows, or with another header, it is an error (a case must not depend on where it ran)."""
    rows: Dict[int, str] = {}
    for r in results:
        if r.header != header:
            raise SweepError(f"case {r.case}: header {r.header!r} differs from {header!r}")
        if not 0 <= r.case < total:
            raise SweepError(f"case {r.case} is outside the sweep's {total} cases")
        seen = rows.setdefault(r.case, r.row)
        if seen != r.row:
            raise SweepError(f"case {r.case} gave two different rows:\n{seen}\n{r.row}")
    missing = [k for k in range(total) if k not in rows]
    if missing:
        raise SweepError(f"{len(missing)} cases missing, e.g. {missing[:10]}")
    return header + "\n" + "".join(rows[k] + "\n" for k in range(total))


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class _Journal:
    """OUT/dask-journal.jsonl: one line per finished case (its row), flushed as it arrives, so
    that a rerun of the same sweep into the same directory runs only the missing cases.

    Its first line holds the sweep's fingerprint, as ``guideway sweep --print-fingerprint``
    gives it (the model, the contents of its data files, the cases, the metrics: the Rust
    journal's key), and a hash of the binary; a journal of another sweep is refused, and so is
    a line that is not a journal entry (with its line number, as the Rust journal does)."""

    def __init__(self, path: Path, fingerprint: str, binary_hash: str, total: int):
        self.path = path
        self.done: Dict[int, CaseResult] = {}
        if path.exists():
            try:
                lines = path.read_text().split("\n")
            except (OSError, UnicodeDecodeError) as e:
                raise SweepError(f"{path}: cannot read the journal: {e}") from None
            # A last line cut short by an interruption has no "\n" after it: dropped.
            complete, tail = lines[:-1], lines[-1]
            if complete:
                head = self._parse(complete[0], 1, "not a guideway_dask journal")
                if (head.get("guideway_dask_journal") != 2 or head.get("fingerprint") != fingerprint
                        or head.get("binary") != binary_hash or head.get("cases") != total):
                    raise SweepError(
                        f"{path} belongs to a different sweep (the model, its data files, the "
                        "cases, the metrics or the binary changed): use another --out directory, "
                        "or delete the journal to start afresh"
                    )
                for n, line in enumerate(complete[1:], start=2):
                    if not line.strip():
                        continue
                    e = self._parse(line, n, "broken journal entry")
                    try:
                        r = CaseResult(int(e["case"]), str(e["header"]), str(e["row"]),
                                       float(e["seconds"]), str(e["worker"]))
                    except (KeyError, TypeError, ValueError) as err:
                        raise SweepError(f"{path}: line {n}: broken journal entry: "
                                         f"{type(err).__name__}: {err}") from None
                    if not 0 <= r.case < total:
                        raise SweepError(f"{path}: line {n}: case {r.case} is outside this "
                                         f"sweep's {total} cases")
                    self.done.setdefault(r.case, r)
            if tail or not complete:
                keep = "".join(x + "\n" for x in complete)
                _write_atomic(path, keep)
        self.file = open(path, "a")
        if path.stat().st_size == 0:
            self.file.write(json.dumps({"guideway_dask_journal": 2, "fingerprint": fingerprint,
                                        "binary": binary_hash, "cases": total}) + "\n")
            self.file.flush()

    def _parse(self, line: str, n: int, what: str) -> dict:
        try:
            v = json.loads(line)
        except json.JSONDecodeError as e:
            raise SweepError(f"{self.path}: line {n}: {what} ({e})") from None
        if not isinstance(v, dict):
            raise SweepError(f"{self.path}: line {n}: {what} (not a JSON object)")
        return v

    def append(self, r: CaseResult) -> None:
        self.file.write(json.dumps(dataclasses.asdict(r)) + "\n")
        self.file.flush()
        os.fsync(self.file.fileno())

    def close(self) -> None:
        self.file.close()


def sweep_fingerprint(binary: str, args: SweepArgs, cwd: str) -> str:
    """The sweep's fingerprint as the binary computes it (``--print-fingerprint``): one
    definition for the local and the Dask runner, covering the data files' contents."""
    cmd = [binary, "sweep", *args.case_args(), "--print-fingerprint"]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        msg = p.stderr.strip() or f"exit status {p.returncode}"
        if "--print-fingerprint" in p.stderr and "unexpected argument" in p.stderr:
            msg += " (this guideway binary predates `sweep --print-fingerprint`: rebuild it)"
        raise SweepError(msg)
    fp = p.stdout.strip()
    if len(fp) != 32 or any(c not in "0123456789abcdef" for c in fp):
        raise SweepError(f"`guideway sweep --print-fingerprint` printed {p.stdout!r}")
    return fp


def _binary_hash(binary: str) -> str:
    return hashlib.sha256(Path(binary).read_bytes()).hexdigest()[:32]


#: The lock file of an output directory: the one `guideway sweep` takes (src/sweep/mod.rs).
LOCK_FILE = "sweep.lock"


class _DirLock:
    """An exclusive flock on OUT/sweep.lock, held while the sweep runs: a second sweep (Dask
    or local) into the same directory is refused instead of running every case again."""

    def __init__(self, out: Path):
        import fcntl

        self.path = out / LOCK_FILE
        self.file = open(self.path, "a")
        try:
            fcntl.flock(self.file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self.file.close()
            raise SweepError(
                f"{out}: another sweep is running into this directory (it holds {self.path}): "
                "wait for it to finish, or give another --out"
            ) from None

    def close(self) -> None:
        self.file.close()  # closing releases the lock


def upload_package(client) -> None:
    """Send this package (a zip of its .py files) to the scheduler and every worker, present
    and future (``Client.upload_file``): the cluster needs only ``distributed`` installed."""
    import zipfile

    here = Path(__file__).resolve().parent
    with tempfile.TemporaryDirectory(prefix="guideway-dask-upload-") as tmp:
        z = Path(tmp) / "guideway_dask.zip"
        with zipfile.ZipFile(z, "w") as f:
            for py in sorted(here.glob("*.py")):
                f.write(py, f"guideway_dask/{py.name}")
        client.upload_file(str(z), load=True)


def run_sweep(
    args: SweepArgs,
    client,
    binary: Optional[str] = None,
    retries: int = 2,
    progress: Optional[Callable[[int, int], None]] = None,
    expanded: Optional[Tuple[str, List[str]]] = None,
    ship_package: bool = True,
) -> SweepResult:
    """Run the sweep on the cluster of ``client`` (a ``distributed.Client``) and write
    OUT/cases.csv (as the local sweep's), OUT/summary.txt and OUT/dask-journal.jsonl.

    ``retries``: how often a task that raised is run again (a lost worker's tasks are
    rescheduled by Dask anyway). ``progress(done, total)`` is called as cases finish.
    ``expanded``: the result of :func:`expand_cases` when the caller has it already.
    ``ship_package``: upload this package to the scheduler and the workers first (see
    :func:`upload_package`)."""
    from distributed import as_completed

    if ship_package:
        upload_package(client)

    started = time.perf_counter()
    binary = find_binary(binary)
    cwd = os.getcwd()
    list_header, rows = expanded or expand_cases(binary, args, cwd)
    total = len(rows)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fp = sweep_fingerprint(binary, args, cwd)
    # Held to the end (summary included); closing the file releases it.
    lock = _DirLock(out)
    try:
        journal = _Journal(out / "dask-journal.jsonl", fp, _binary_hash(binary), total)
        results: List[CaseResult] = list(journal.done.values())
        resumed = len(results)
        tasks = [
            CaseTask(k, list_header, rows[k], binary, cwd, args.model, tuple(args.metrics))
            for k in range(total)
            if k not in journal.done
        ]
        seen = set(journal.done)
        try:
            if tasks:
                keys = [f"guideway-case-{fp}-{t.case}" for t in tasks]
                futures = client.map(_remote_case, [dataclasses.astuple(t) for t in tasks], key=keys, retries=retries, pure=False)
                try:
                    for fut, t in as_completed(futures, with_results=True):
                        r = CaseResult(*t)
                        results.append(r)
                        if r.case not in seen:
                            seen.add(r.case)
                            journal.append(r)
                        if progress:
                            progress(len(seen), total)
                except BaseException:
                    client.cancel(futures)
                    raise
            header = next((r.header for r in results), "")
            text = assemble(header, total, results)
            _write_atomic(out / "cases.csv", text)
        finally:
            journal.close()
        wall = time.perf_counter() - started
        ran = total - resumed
        # An ok row ends in status "ok" and an empty (quoted) error cell.
        ok = sum(1 for r in {r.case: r.row for r in results}.values() if r.endswith(',ok,""'))
        workers = len(client.scheduler_info().get("workers", {}))
        res = SweepResult(
            total=total,
            ran=ran,
            resumed=resumed,
            ok=ok,
            failed=total - ok,
            wall_seconds=wall,
            cases_per_second=ran / wall if wall > 0 else 0.0,
            workers=workers,
            files=[out / "cases.csv", out / "summary.txt"],
        )
        _write_atomic(out / "summary.txt", _summary(args, res))
        return res
    finally:
        lock.close()


def _summary(args: SweepArgs, r: SweepResult) -> str:
    return (
        f"sweep of {args.model} on Dask\n"
        f"{r.total} cases: {r.ok} ok, {r.failed} failed\n"
        f"this run: {r.ran} cases in {r.wall_seconds:.2f} s on {r.workers} workers "
        f"({r.cases_per_second:.2f} cases/s); {r.resumed} taken from the journal\n"
    )


def main_progress(quiet: bool) -> Optional[Callable[[int, int], None]]:
    """A one-line progress counter on stderr (when it is a terminal and not quiet)."""
    if quiet or not sys.stderr.isatty():
        return None

    def show(done: int, total: int) -> None:
        end = "\n" if done == total else ""
        print(f"\r{done}/{total} cases", end=end, file=sys.stderr, flush=True)

    return show

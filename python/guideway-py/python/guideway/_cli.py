"""The `guideway` command of the wheel: runs the executable shipped in the package, which finds
the FMU runtime library beside itself (so `guideway export` needs no Rust toolchain)."""

import os
import sys

from . import executable


def main() -> None:
    exe = str(executable())
    if not os.access(exe, os.X_OK):
        sys.exit(f"guideway: the packaged executable {exe} is missing or not executable")
    os.execv(exe, [exe] + sys.argv[1:])


if __name__ == "__main__":
    main()

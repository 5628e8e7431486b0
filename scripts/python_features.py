#!/usr/bin/env python3
"""Fails, listing them, where a dependency of the Python crate would be built with other features by
maturin (which builds that crate alone) than by the workspace's test build: maturin would then build
it, and everything above it, a second time. The fix is a line in python/Cargo.toml's list of the
workspace's features (docs/decisions/0002-one-feature-set-for-the-python-build.md)."""

import subprocess
import sys


def resolved(*selection):
    """The (package, features) of the target's dependencies (proc macros and what they use, which
    run on the host and are resolved apart, are left out)."""
    out = subprocess.run(["cargo", "tree", *selection, "-e", "normal,dev", "--prefix", "depth", "--format", "{p}|{f}"], check=True, capture_output=True, text=True).stdout
    found, host_below = set(), None
    for line in out.splitlines():
        depth = len(line) - len(line.lstrip("0123456789"))
        if depth == 0 or "|" not in line:
            continue
        level = int(line[:depth])
        if host_below is not None and level > host_below:
            continue
        host_below = None
        entry = line[depth:]
        if "(proc-macro)" in entry:
            host_below = level
            continue
        found.add(entry.replace(" (*)", ""))
    return found


workspace = resolved("--workspace", "--all-features")
python = resolved("-p", "quadgait-python", "--all-features")
differ = sorted(python - workspace)
if differ:
    print("error: maturin's build of quadgait-python resolves these dependencies with other features than the workspace's (package|features):", file=sys.stderr)
    for line in differ:
        theirs = sorted(w.split("|", 1)[1] for w in workspace if w.split("|", 1)[0] == line.split("|", 1)[0])
        print(f"  {line}   (workspace: {' / '.join(theirs) or 'absent'})", file=sys.stderr)
    sys.exit(1)
print(f"ok ({len(python)} packages)")

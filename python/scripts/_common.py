"""Shared start-up of the figure scripts: find the sphdrp package, parse the common options.

The package is imported as installed (the .pth file scripts/install_python_path.sh writes,
pointing at <build>/python, where the compiled module lives); failing that, from this source
tree (python/), where plotting from files still works without the compiled module.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

try:
    import sphdrp  # noqa: F401
except ImportError:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    import sphdrp  # noqa: F401

from sphdrp.figures import Skip  # noqa: E402


def parser(description: str, default_out: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--out", default=default_out,
                   help=f"output path without extension; writes .png and .svg (default {default_out})")
    return p


def run(make, *args, **kwargs) -> int:
    """Calls a sphdrp.figures.make_* function; prints what it wrote or why it skipped.
    Exit status 0 either way (a skipped figure is not an error); 2 on unreadable data."""
    try:
        paths = make(*args, **kwargs)
    except Skip as e:
        print(f"{make.__name__}: skipped: {e}")
        return 0
    except (ValueError, KeyError) as e:
        print(f"{make.__name__}: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(f"wrote {p}")
    return 0

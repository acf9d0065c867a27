#!/usr/bin/env bash
# Makes `import sphdrp` work under /usr/bin/python3 without a PYTHONPATH: writes a .pth file
# (one line, the absolute path of <build>/python, where the build assembles the package with
# its compiled module sphdrp._core) into the interpreter's site-packages directory
# (site.getsitepackages()[0], /usr/local/lib/python3.X/dist-packages on Debian), or into the
# user site directory when that one is not writable and sudo is not available.
#
# Usage: scripts/install_python_path.sh [BUILD_DIR]    (default: build)
# Idempotent; the last call wins (the .pth points at one build). Remove the file to undo:
#   /usr/bin/python3 -c "import site; print(site.getsitepackages()[0])"   # holds sphdrp.pth
set -euo pipefail
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
build=${1:-build}
if [ ! -d "$build/python/sphdrp" ]; then
  echo "install_python_path: $build/python/sphdrp not found (build with the Python module first:" \
       "scripts/build.sh); nothing written" >&2
  exit 0
fi
pkgdir=$(cd "$build/python" && pwd)
site_dir=$("$PY" -c "import site; print(site.getsitepackages()[0])")
pth="$site_dir/sphdrp.pth"
if mkdir -p "$site_dir" 2>/dev/null && [ -w "$site_dir" ]; then
  printf '%s\n' "$pkgdir" > "$pth"
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  printf '%s\n' "$pkgdir" | sudo tee "$pth" >/dev/null
else
  site_dir=$("$PY" -c "import site; print(site.getusersitepackages())")
  mkdir -p "$site_dir"
  pth="$site_dir/sphdrp.pth"
  printf '%s\n' "$pkgdir" > "$pth"
fi
if "$PY" -c "import sphdrp, sys; sys.exit(0 if sphdrp.have_core() else 1)" 2>/dev/null; then
  echo "install_python_path: $pth -> $pkgdir (import sphdrp works, with sphdrp._core)"
else
  echo "install_python_path: $pth -> $pkgdir (warning: sphdrp._core not importable yet)" >&2
fi

#!/usr/bin/env bash
# Makes `import icedem` work for the system's Python (and for a different python3 first in PATH):
# writes icedem.pth, naming the Python package of a build folder (default build/release), into
# each interpreter's site-packages. Run after the build (tools/main-job.sh does).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
package_dir=$(cd "$build/python" && pwd)
[ -f "$package_dir/icedem/__init__.py" ] || {
  echo "install-python.sh: $build/python holds no icedem package; build first" >&2
  exit 1
}
interpreters=()
[ -x /usr/bin/python3 ] && interpreters+=(/usr/bin/python3)
if command -v python3 >/dev/null && [ "$(command -v python3)" != /usr/bin/python3 ]; then
  interpreters+=("$(command -v python3)")
fi
for py in "${interpreters[@]}"; do
  # the module is built for one interpreter's extension suffix (e.g. .cpython-311-x86_64-linux-gnu.so)
  suffix=$("$py" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
  if ! ls "$package_dir"/icedem/_core"$suffix" >/dev/null 2>&1; then
    echo "icedem: skipped $py: the module was built for another Python (no _core$suffix)"
    continue
  fi
  site=$("$py" -c 'import site; print(site.getsitepackages()[0])')
  if ! mkdir -p "$site" 2>/dev/null || [ ! -w "$site" ]; then
    site=$("$py" -c 'import site; print(site.getusersitepackages())')  # not root: the user's
    mkdir -p "$site"
  fi
  echo "$package_dir" > "$site/icedem.pth"
  echo "icedem: $py imports the package of $package_dir (through $site/icedem.pth)"
done

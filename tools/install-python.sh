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
  site=$("$py" -c 'import site; print(site.getsitepackages()[0])')
  mkdir -p "$site"
  echo "$package_dir" > "$site/icedem.pth"
  echo "icedem: $py imports the package of $package_dir (through $site/icedem.pth)"
done

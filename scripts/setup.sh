# Shared by scripts/run and scripts/test (sourced, not run): installs the missing Debian
# packages of scripts/debian-packages.txt, then configures and builds a CMake preset.
NICOBENCH_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

nicobench_missing_packages() {
  local package
  while read -r package; do
    dpkg-query -W -f='${Status}\n' "$package" 2>/dev/null | grep -q '^install ok installed$' ||
      echo "$package"
  done < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$NICOBENCH_ROOT/scripts/debian-packages.txt" | awk '{print $1}')
}

nicobench_ensure_packages() {
  local missing
  missing=$(nicobench_missing_packages | tr '\n' ' ' | sed 's/ *$//')
  [ -z "$missing" ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "nicobench: missing Debian packages; install them as root with:" >&2
    echo "apt-get update && apt-get install -y --no-install-recommends $missing" >&2
    exit 2
  fi
  echo "nicobench: installing missing Debian packages: $missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing >&2
}

# nicobench_build PRESET: configure once, then build incrementally. Build output goes to
# stderr so that nicobench's own stdout stays clean for pipes.
nicobench_build() {
  local preset=$1
  cd "$NICOBENCH_ROOT" || exit 2
  if [ ! -f "build/$preset/CMakeCache.txt" ]; then
    cmake --preset "$preset" >&2 || exit 2
  fi
  cmake --build --preset "$preset" >&2 || exit 2
}

# Shared by the scripts: paths and a ROS environment that works from any shell.
# shellcheck shell=bash
PWLIO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PWLIO_WS="${PWLIO_WS:-$PWLIO_ROOT/.build/ws}"
# Debian's python must come first: a pyenv python3 breaks catkin and rosbag.
export PATH="/usr/bin:/bin:$PATH"
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export PYTHONDONTWRITEBYTECODE=1

pwlio_source_ws() {
  if [ ! -f "$PWLIO_WS/devel/setup.bash" ]; then
    echo "error: workspace not built ($PWLIO_WS); run scripts/setup" >&2
    return 1
  fi
  # setup.bash reads unset variables; relax nounset while sourcing it.
  set +u
  # shellcheck disable=SC1091
  source "$PWLIO_WS/devel/setup.bash"
  set -u
}

pwlio_bin() {  # path of an executable built in the workspace
  echo "$PWLIO_WS/devel/lib/pointwise_lio/$1"
}

# Installs the given Debian packages that are not installed yet (idempotent, non-interactive,
# sudo when not root). Used by setup (everything) and fuzz (clang, only when fuzzing).
pwlio_install_missing() {
  local missing=() pkg status
  for pkg in "$@"; do
    status="$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)"
    [ "$status" = "installed" ] || missing+=("$pkg")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

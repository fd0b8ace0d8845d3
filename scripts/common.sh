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

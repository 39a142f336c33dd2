# source env.sh  (bash): a shell where rosrun/roslaunch/rostest dynamic_drive ... work.
# Puts this clone's venv first on PATH and sources its catkin workspace (both made by `make setup`).
_dd_here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
DD_ROOT=$_dd_here
. "$_dd_here/tools/common.sh"
if [ ! -f "$DD_WS/devel/setup.bash" ] || [ ! -x "$DD_VENV/bin/python" ]; then
  echo "env.sh: no workspace at $DD_WS yet; run 'make setup' in $_dd_here first" >&2
else
  export VIRTUAL_ENV=$DD_VENV
  export PATH=$DD_VENV/bin:${PATH#"$DD_VENV/bin:"}
  # catkin's setup scripts (and Debian's /etc/catkin/profile.d) read unset variables: allow that while they
  # run, even when the caller uses `set -u`, then restore the caller's setting.
  case $- in *u*) _dd_nounset=1; set +u ;; *) _dd_nounset= ;; esac
  # shellcheck disable=SC1091
  . "$DD_WS/devel/setup.bash"
  [ -n "$_dd_nounset" ] && set -u
  unset _dd_nounset
  export DYNAMIC_DRIVE_ROOT=$_dd_here
fi
unset _dd_here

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
  # shellcheck disable=SC1091
  . "$DD_WS/devel/setup.bash"
  export DYNAMIC_DRIVE_ROOT=$_dd_here
fi
unset _dd_here

# Shared by env.sh and tools/setup.sh: where this clone keeps its venv and catkin workspace.
# Both live outside the repository (rosrun searches the whole package folder for executables, so a workspace
# inside it would make every `rosrun dynamic_drive NODE` ambiguous), keyed by the clone's path so that two
# clones never share one. Override with DYNAMIC_DRIVE_CACHE.
DD_ROOT=${DD_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)}
DD_KEY=$(printf '%s' "$DD_ROOT" | sha1sum | cut -c1-12)
DD_CACHE=${DYNAMIC_DRIVE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/dynamic_drive/$DD_KEY}
DD_VENV=$DD_CACHE/venv
DD_WS=$DD_CACHE/ws

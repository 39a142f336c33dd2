#!/usr/bin/env bash
# make test: lint, then pytest over test/ (ROS-free core tests, and the rostest .test files, each run by
# test/test_rostests.py under its own master on a free port). ROS_HOME and ROS_LOG_DIR point into a temp
# dir so that two runs never share logs or a master.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
source ./env.sh
[ -n "${DYNAMIC_DRIVE_ROOT:-}" ] || { echo "env.sh did not load; run make setup" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/dynamic_drive_test.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export ROS_HOME="$tmp/ros_home" ROS_LOG_DIR="$tmp/ros_log"
# Every test graph is on this machine: name it localhost, so a hostname that does not resolve (a fresh
# container or chroot) cannot break the tests.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
unset ROS_MASTER_URI_OVERRIDE

echo "== lint"
python_files=$(git ls-files '*.py' 'scripts/*' 'cfg/*.cfg' 2>/dev/null || find src scripts test tools bench cfg -name '*.py')
# vermin: every Python file must run on 3.8 (Ubuntu 20.04 / Noetic). --violations: only report what breaks it.
vermin -q --no-tips --violations --eval-annotations --backport dataclasses --target=3.8- $python_files
ruff check --quiet .
# mypy: the static type check of src/ (configured in pyproject.toml).
mypy --no-error-summary
# catkin_lint wants the package folder named like the package: lint it through the workspace link.
catkin_lint -q -W2 --strict "$(rospack find dynamic_drive)"
echo "lint: ok"
[ "${1:-}" = "--lint-only" ] && exit 0

echo "== tests"
# pytest-xdist: one worker per core (each rostest runs on its own master and port; more workers than cores
# starve the timed parts of the rostests and the screenshots).
workers=${DD_TEST_WORKERS:-$(nproc)}
python -m pytest -q -p no:cacheprovider -n "$workers" test "$@"

# Sourced by the scripts/make-*-fixtures.sh scripts (SPDX-License-Identifier: GPL-3.0-or-later):
#
#   run_blender SCRIPT.py ARGS...    runs scripts/blender/SCRIPT.py in Blender, headless
#
# Blender runs with factory settings (the user's preferences and add-ons cannot change a fixture)
# and exits 1 when the script raises (--python-exit-code), not 0 as it does by default. Its own
# chatter goes to a log that is printed only when the run fails; on success only the script's
# lines (those starting "SCRIPT:", e.g. "make_rigs: wrote ...") are shown. A run that exits 0 but
# never printed such a line is a failure too (the script did not get to its end).
run_blender() {
  local script=$1
  shift
  local tag log
  tag=$(basename "$script" .py)
  log=$(mktemp)
  if blender --background --factory-startup --python-exit-code 1 --python "scripts/blender/$script" -- "$@" \
    >"$log" 2>&1 && grep "^$tag:" "$log"; then
    rm -f "$log"
    return 0
  fi
  cat "$log"
  rm -f "$log"
  echo "run_blender: scripts/blender/$script failed (Blender's output above)" >&2
  return 1
}

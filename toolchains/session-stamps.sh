# Sourced by run-demo.sh and train-models.sh: when a rendered session, or models
# learned from sessions, are still what this build would make.
#
# A session is stamped with `wayword sim --fingerprint` (the simulator's sources and
# build settings): it is rendered again only when the simulator changed, not whenever
# any component was rebuilt. Models are stamped with the wayword binary's own hash: a
# rebuilt decoder learns them again.

# The fingerprint sessions rendered by WAYWORD (a built binary) carry.
session_fingerprint() { "$1" sim --fingerprint; }

# The fingerprint models learned by WAYWORD carry.
models_fingerprint() { sha256sum "$1" | cut -c1-16; }

# Whether STAMP (a file) holds FINGERPRINT.
stamp_matches() { [[ -f "$1" && "$(cat "$1")" == "$2" ]]; }

# Whether SESSION (a directory) was rendered complete by a simulator of FINGERPRINT.
session_current() { stamp_matches "$1/.wayword-complete" "$2"; }

# Renders SESSION afresh with WAYWORD (`wayword sim --out SESSION SIM_ARGS...`) and
# stamps it with FINGERPRINT once complete: a walk cut short is rendered again.
#   render_session WAYWORD SESSION FINGERPRINT SIM_ARGS...
render_session() {
  local wayword=$1 session=$2 fingerprint=$3
  shift 3
  rm -rf "$session"
  mkdir -p "$(dirname "$session")"
  "$wayword" sim --out "$session" "$@" || return 1
  echo "$fingerprint" > "$session/.wayword-complete"
}

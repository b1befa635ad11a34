# Sourced by deploy/local/demo and docs/reproduction/run: start a local furrow-server with
# workers on an SQLite file, export FURROW_SERVER, and stop it on exit (also Ctrl-C or failure);
# furrow_start_dashboard adds the web dashboard over it (docs/dashboards.md), stopped with it.
# Needs: $build (build dir), $data (data dir), $workers; run from the repository root.

furrow_server_pid=""
furrow_dashboard_pid=""

furrow_stop_server() {
  if [ -n "$furrow_dashboard_pid" ] && kill -0 "$furrow_dashboard_pid" 2>/dev/null; then
    echo "stopping furrow-dashboard (pid $furrow_dashboard_pid)"
    kill -TERM "$furrow_dashboard_pid" 2>/dev/null || true
  fi
  furrow_dashboard_pid=""
  if [ -n "$furrow_server_pid" ] && kill -0 "$furrow_server_pid" 2>/dev/null; then
    echo "stopping furrow-server (pid $furrow_server_pid) and its workers"
    kill -TERM "$furrow_server_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$furrow_server_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$furrow_server_pid" 2>/dev/null || true
  fi
  furrow_server_pid=""
}

# Waits (TRIES x 0.1 s) for process PID to write a line to LOG that the sed expression SED_EXPR
# prints from, and prints that; on the process's exit or the time running out it prints the log
# and why (NAME, WHAT) and fails.
# Usage: furrow_wait_for_line PID LOG SED_EXPR TRIES NAME WHAT
furrow_wait_for_line() {
  local pid=$1 log=$2 expr=$3 tries=$4 name=$5 what=$6 found=""
  for _ in $(seq "$tries"); do
    found=$(sed -n "$expr" "$log" | head -n 1)
    [ -n "$found" ] && { echo "$found"; return 0; }
    if ! kill -0 "$pid" 2>/dev/null; then
      cat "$log" >&2; echo "$name exited" >&2; return 1
    fi
    sleep 0.1
  done
  cat "$log" >&2; echo "$name did not report $what" >&2; return 1
}

furrow_start_server() {
  mkdir -p "$data/beds"
  local log="$data/server.log"
  trap 'rc=$?; trap - EXIT; furrow_stop_server; exit $rc' EXIT
  trap 'echo; echo "interrupted"; exit 130' INT TERM
  "$build/server/furrow-server" --db "$data/furrow.db" --listen 127.0.0.1:0 \
    --workers "$workers" --worker-binary "$build/worker/furrow-worker" \
    --bed-cache "$data/beds" >"$log" 2>&1 &
  furrow_server_pid=$!
  local port
  port=$(furrow_wait_for_line "$furrow_server_pid" "$log" \
    's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' 200 furrow-server "its port") || exit 1
  export FURROW_SERVER=127.0.0.1:$port
  echo "furrow-server on $FURROW_SERVER with $workers worker(s); store $data/furrow.db; log $log"
}

# The dashboard on a free loopback port, reading $FURROW_SERVER without a token (the server above
# is in open mode). Exports FURROW_DASHBOARD_URL.
furrow_start_dashboard() {
  local log="$data/dashboard.log"
  if ! command -v node >/dev/null || [ ! -d dashboard/node_modules ]; then
    echo "the dashboard needs Node.js and dashboard/node_modules: run deploy/install-deps" >&2
    exit 1
  fi
  node dashboard/src/main.js --server "$FURROW_SERVER" --no-login --port 0 >"$log" 2>&1 &
  furrow_dashboard_pid=$!
  FURROW_DASHBOARD_URL=$(furrow_wait_for_line "$furrow_dashboard_pid" "$log" \
    's/^dashboard on \(http[^ ]*\)$/\1/p' 100 furrow-dashboard "its URL") || exit 1
  export FURROW_DASHBOARD_URL
  echo "dashboard on $FURROW_DASHBOARD_URL (log $log)"
}

#!/usr/bin/env bash
# e2e: deploy/local/demo end to end on the built tree (no install, no rebuild): a two-point
# gang-angle sweep (0 and 30 deg) on two local workers. Asserts: exit 0; the results table has one
# succeeded row per gang angle; the CSV and the HTML report (the dashboard's study page as one
# file, carrying both runs' pictures and histories) are written; the dashboard's URL is printed (and the
# dashboard stopped with the demo, which is not on a terminal here); and the lateral force at
# 30 deg exceeds that at 0 deg by more than twice the combined standard error -- the study's
# trend (PFC: -6.43 N at 0 deg, 101.64 N at 30 deg), a check of direction, not a fit to its numbers.
# Usage: demo_test.sh SOURCE_DIR BUILD_DIR   (env FURROW_DEMO_FIDELITY, default test)
set -euo pipefail
src=$1
build=$2
fidelity=${FURROW_DEMO_FIDELITY:-test}
tmp=$(mktemp -d /tmp/furrow-demo-test-XXXXXX)
fail() { echo "FAIL: $*"; echo "(demo output and data kept in $tmp)"; exit 1; }
# Beds are deterministic and cached by content hash: keep them in the build tree so a rerun of
# this test skips the bed preparation. Everything else starts fresh.
mkdir -p "$build/tests/e2e/demo-beds"
ln -s "$build/tests/e2e/demo-beds" "$tmp/beds"

set +e
"$src/deploy/local/demo" --gang-angles 0,30 --fidelity "$fidelity" --workers 2 \
  --data-dir "$tmp" --build-dir "$build" --no-install --no-build >"$tmp/demo.out" 2>&1
rc=$?
set -e
cat "$tmp/demo.out"
[ "$rc" = 0 ] || fail "demo exited $rc"

study=$(sed -n 's/^study \(st-[0-9a-f]*\)$/\1/p' "$tmp/demo.out" | head -n 1)
[ -n "$study" ] || fail "no study id printed"
# The table: one succeeded row per gang angle, each naming its fidelity.
rows=$(grep -cE "^$study-r[0-9]+ +gang=(0|30)deg .* succeeded .* $fidelity " "$tmp/demo.out" || true)
[ "$rows" = 2 ] || fail "results table: expected 2 succeeded rows (0 and 30 deg), found $rows"
grep -qE '^run_id +label +tool +gang_angle_deg' "$tmp/demo.out" || fail "no results table header"

url=$(sed -n 's|^dashboard      : \(http://127\.0\.0\.1:[0-9]*/\) .*|\1|p' "$tmp/demo.out")
[ -n "$url" ] || fail "no dashboard URL printed"
grep -q "^dashboard on $url" "$tmp/dashboard.log" || fail "the dashboard did not serve $url (see $tmp/dashboard.log)"
port=${url##*:}; port=${port%/}
! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || fail "the dashboard at $url is still up after the demo ended"

csv="$tmp/$study.csv"
html="$tmp/$study.html"
[ -s "$csv" ] || fail "no CSV at $csv"
[ -s "$html" ] || fail "no HTML report at $html"
grep -q 'window.FURROW_EMBED' "$html" || fail "report: no embedded results"
grep -q 'uPlot' "$html" || fail "report: no uPlot"
! grep -q '<script src=' "$html" || fail "report: loads a script from elsewhere (it must open offline)"
views=$(grep -o '"top_view":{' "$html" | wc -l)
[ "$views" = 2 ] || fail "report: expected a top view per run (2), found $views"
histories=$(grep -o '"/api/runs/[^"]*/history":' "$html" | wc -l)
[ "$histories" = 2 ] || fail "report: expected a force history per run (2), found $histories"
[ "$(wc -l <"$csv")" = 3 ] || fail "CSV: expected a header and 2 rows"

# Lateral force by gang angle from the CSV (columns found by name).
read -r lat0 se0 lat30 se30 < <(awk -F, '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
  { g = $col["gang_angle_deg"] + 0; lat[g] = $col["lateral_n"]; se[g] = $col["lateral_n_se"] }
  END { print lat[0], se[0], lat[30], se[30] }' "$csv")
echo "lateral force: 0 deg $lat0 +- $se0 N, 30 deg $lat30 +- $se30 N (fidelity $fidelity)"
awk -v a="$lat0" -v sa="$se0" -v b="$lat30" -v sb="$se30" \
  'BEGIN { exit !(b - a > 2 * sqrt(sa * sa + sb * sb)) }' ||
  fail "lateral force at 30 deg ($lat30 N) does not exceed that at 0 deg ($lat0 N) by 2 SE"
rm -rf "$tmp"
echo "PASS"

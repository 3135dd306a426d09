#!/usr/bin/env bash
# Opens a simulated run's report.html in headless Chromium (Debian's package):
# no script errors, the replay advances, the canvas and the screenshot are not
# blank. Usage: browser_test.sh OMNIWBC_CLI SOURCE_DIR WORK_DIR
set -euo pipefail
cli="$1"; src="$2"; work="$3"
browser="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$browser" ]; then
  echo "FAIL: chromium is not installed (scripts/install_deps.sh installs it)"; exit 1
fi
rm -rf "$work"; mkdir -p "$work"
"$cli" sim "$src/scenarios/thesis/whole_body_push.yaml" --out "$work/report" --quiet
page="file://$work/report/report.html"
flags=(--headless=new --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --user-data-dir="$work/profile"
       --window-size=1100,1500 --virtual-time-budget=4000)
timeout 120 "$browser" "${flags[@]}" --enable-logging=stderr --v=0 --dump-dom "$page" > "$work/dom.html" 2> "$work/console.log" || true
timeout 120 "$browser" "${flags[@]}" --screenshot="$work/shot.png" "$page" > /dev/null 2>&1 || true
status_line="$(grep -o '<div id="status"[^>]*>[^<]*' "$work/dom.html" || true)"
echo "status: $status_line"
attr() { sed -n "s/.*data-$1=\"\([0-9]*\)\".*/\1/p" <<< "$status_line"; }
errors="$(attr errors)"; frame="$(attr frame)"; drawn="$(attr drawn)"; colors="$(attr colors)"
fail=0
[ -n "$status_line" ] || { echo "FAIL: the page did not render its status element"; fail=1; }
[ "${errors:-1}" = "0" ] || { echo "FAIL: script errors: $errors"; fail=1; }
if grep -E "Uncaught|CONSOLE\(.*ERROR" "$work/console.log" > /dev/null; then
  echo "FAIL: console errors:"; grep -E "Uncaught|ERROR" "$work/console.log" | head -5; fail=1
fi
[ "${drawn:-0}" -ge 10 ] || { echo "FAIL: the replay drew ${drawn:-0} frames"; fail=1; }
[ "${frame:-0}" -ge 5 ] || { echo "FAIL: the replay did not advance (frame ${frame:-0})"; fail=1; }
[ "${colors:-0}" -ge 8 ] || { echo "FAIL: the canvas holds ${colors:-0} colours (blank?)"; fail=1; }
if [ ! -s "$work/shot.png" ]; then
  echo "FAIL: no screenshot"; fail=1
else
  size=$(stat -c %s "$work/shot.png")
  [ "$(head -c 4 "$work/shot.png" | tail -c 3)" = "PNG" ] || { echo "FAIL: the screenshot is not a PNG"; fail=1; }
  [ "$size" -gt 40000 ] || { echo "FAIL: the screenshot is $size bytes (blank?)"; fail=1; }
  echo "screenshot: $work/shot.png ($size bytes)"
fi
[ "$fail" = 0 ] && echo "PASS: report.html runs in $("$browser" --version 2>/dev/null | head -1)"
exit "$fail"

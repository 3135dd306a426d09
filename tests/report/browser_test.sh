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
# The two-engine report (--engine both): MuJoCo's frames and video beside the replay.
sed -e 's/^duration: 14/duration: 2/' -e '/^variants:/,$d' "$src/scenarios/thesis/whole_body.yaml" > "$work/short.yaml"
echo "mujoco: {frames_fps: 5, image_size: [320, 240]}" >> "$work/short.yaml"
"$cli" sim "$work/short.yaml" --engine both --out "$work/both" --quiet --no-plots
page2="file://$work/both/report.html"
timeout 120 "$browser" "${flags[@]}" --enable-logging=stderr --v=0 --dump-dom "$page2" > "$work/dom2.html" 2> "$work/console2.log" || true
status2="$(grep -o '<div id="status"[^>]*>[^<]*' "$work/dom2.html" || true)"
echo "two engines: $status2"
[ "$(sed -n 's/.*data-errors="\([0-9]*\)".*/\1/p' <<< "$status2")" = "0" ] || { echo "FAIL: script errors in the two-engine report"; fail=1; }
if grep -E "Uncaught|CONSOLE\(.*ERROR" "$work/console2.log" > /dev/null; then
  echo "FAIL: console errors in the two-engine report"; fail=1
fi
grep -q "side by side" "$work/dom2.html" || { echo "FAIL: no side-by-side table"; fail=1; }
n_img=$(grep -o 'short_mujoco_frames/frame_[0-9]*.png' "$work/dom2.html" | sort -u | wc -l)
[ "$n_img" -ge 2 ] || { echo "FAIL: the MuJoCo frames are not shown ($n_img)"; fail=1; }
if command -v ffmpeg > /dev/null; then
  videos="$(sed -n 's/.*data-videos="\([0-9]*\)".*/\1/p' <<< "$status2")"
  [ "${videos:-0}" -ge 1 ] || { echo "FAIL: the browser did not load the MuJoCo video"; fail=1; }
fi
[ "$fail" = 0 ] && echo "PASS: report.html runs in $("$browser" --version 2>/dev/null | head -1)"
exit "$fail"

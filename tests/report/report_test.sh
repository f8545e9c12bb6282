#!/usr/bin/env bash
# gaitspace report on the real binary (issue 6: "the report opens in headless Chromium with all
# figures"): a limit search and a grid on the walker's set, each made into a page that holds
# only inline SVG and PNG data: URLs; Chromium loads a copy with a probe script appended that
# counts the images that decoded and the SVGs with a non-empty bounding box, and takes a
# screenshot that must show colour; the same inputs give the same bytes; bad input gets one line
# and exit 2. Skipped (exit 77) only when Chromium is missing.
# Usage: report_test.sh PATH/TO/gaitspace PATH/TO/png_probe SET.json
browser=$(command -v chromium || command -v chromium-browser)
if [[ -z $browser ]]; then
  echo "SKIP: Chromium is not installed (apt-get install chromium; scripts/setup.sh does)"
  exit 77
fi
source "$(dirname "$0")/../render/checks.sh"
chrome() {  # chrome ARGS... URL: headless, as root too, its profile in $tmp
  "$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
    --user-data-dir="$tmp/profile" --virtual-time-budget=20000 "$@" 2>>"$tmp/chrome.log"
}

# probe PAGE.html NAME IMAGES: Chromium renders every figure (IMAGES thumbnails, every <svg>).
probe_page() {
  local page=$1 name=$2 images=$3 svgs
  svgs=$(grep -o '<svg ' "$page" | wc -l)
  sed 's|</body></html>|<script>\
addEventListener("load", () => {\
  const im = [...document.images], sv = [...document.querySelectorAll("svg")];\
  const ok_im = im.filter(i => i.complete \&\& i.naturalWidth > 0).length;\
  const ok_sv = sv.filter(s => { const b = s.getBBox(); return b.width > 0 \&\& b.height > 0; }).length;\
  const p = document.createElement("pre"); p.id = "probe";\
  p.textContent = "images " + ok_im + "/" + im.length + " svgs " + ok_sv + "/" + sv.length;\
  document.body.appendChild(p);\
});\
</script></body></html>|' "$page" >"$tmp/probe.html"
  chrome --dump-dom "file://$tmp/probe.html" >"$tmp/dom.html"
  local got
  got=$(grep -o 'images [0-9]*/[0-9]* svgs [0-9]*/[0-9]*' "$tmp/dom.html")
  [[ $got == "images $images/$images svgs $svgs/$svgs" ]] && ok || bad "$name: Chromium shows '$got', want images $images/$images svgs $svgs/$svgs"
  (( svgs >= 3 )) && ok || bad "$name: only $svgs figures"
  chrome --window-size=1200,2400 --screenshot="$tmp/page.png" "file://$page" >/dev/null
  local chromatic
  read -r _ _ chromatic _ _ < <("$probe" stats "$tmp/page.png" 0 0 1200 2400)
  (( chromatic > 5000 )) && ok || bad "$name: screenshot has only ${chromatic:-no} coloured pixels"
}

self_contained() {  # self_contained PAGE NAME: no script, no address but SVG's namespace
  local page=$1 name=$2
  ! grep -q '<script' "$page" && ok || bad "$name: has a script"
  [[ $(grep -o 'http[s]*://[^"]*' "$page" | sort -u) == "http://www.w3.org/2000/svg" ]] && ok || bad "$name: links elsewhere"
}

"$bin" report --help >/dev/null && ok || bad "report --help"
run "limit search" 0 "$bin" sweep "$set_json" --limits --max-weight 2 --step 1 --tolerance 0.25 --cycles 2 --quiet -o "$tmp/lim.csv"
run "grid" 1 "$bin" sweep "$set_json" --grid normal,tired --range -1:2 --step 0.75 --cycles 2 --quiet -o "$tmp/grid.csv"

run "report limits" 0 "$bin" report "$tmp/lim.csv" "$set_json" -o "$tmp/lim.html" --thumbnails 6
grep -q "6 of 6 thumbnails" "$tmp/out" && ok || { bad "limits: not 6 thumbnails"; cat "$tmp/out" "$tmp/err"; }
self_contained "$tmp/lim.html" limits
grep -q '<h2 id="limits">' "$tmp/lim.html" && grep -q '<td class="l">w_tired</td>' "$tmp/lim.html" && ok || bad "limits: no limits table"
probe_page "$tmp/lim.html" limits 6

run "report grid" 0 "$bin" report "$tmp/grid.csv" "$set_json" -o "$tmp/grid.html" --thumbnails 4 --quiet
[[ ! -s "$tmp/out" ]] && ok || bad "--quiet printed"
grep -q 'Grid normal x tired' "$tmp/grid.html" && ok || bad "grid: no heat map"
probe_page "$tmp/grid.html" grid 4
mv "$tmp/grid.html" "$tmp/grid1.html"
run "report again" 0 "$bin" report "$tmp/grid.csv" "$set_json" -o "$tmp/grid.html" --thumbnails 4 --quiet
cmp -s "$tmp/grid1.html" "$tmp/grid.html" && ok || bad "the same inputs gave a different page"

run "report without set" 0 "$bin" report "$tmp/grid.csv" -o "$tmp/noset.html"
grep -q 'No gait set given' "$tmp/noset.html" && ! grep -q '<img' "$tmp/noset.html" && ok || bad "no set: fit section or images"

run "missing csv" 2 "$bin" report "$tmp/nope.csv" -o "$tmp/x.html"
one_line_error "missing csv" "nope.csv"
run "not html" 2 "$bin" report "$tmp/grid.csv" -o "$tmp/x.txt"
one_line_error "not html" "x.txt"
"$bin" fit "$(dirname "$set_json")/walk_normal.bvh" --name normal -o "$tmp/one.json" >/dev/null 2>&1
run "other gaits" 2 "$bin" report "$tmp/grid.csv" "$tmp/one.json" -o "$tmp/x.html"
one_line_error "other gaits" "not the CSV's weight columns"
# Same gaits, another fit: the CSV's recorded fingerprint tells.
sed 's/"name": "normal"/"name": "normal" /' "$set_json" >"$tmp/other.json"
run "other set" 2 "$bin" report "$tmp/grid.csv" "$tmp/other.json" -o "$tmp/x.html"
one_line_error "other set" "not the set the sweep judged"
[[ ! -e $tmp/x.html ]] && ok || bad "a failed report left a file"

finish report

#!/usr/bin/env bash
# The viewer under Xvfb: it opens, a --screenshot shows the humanoid (coloured pixels right of
# the panel) and the panel (ImGui's blue sliders and title bar top-left), the --weights change
# the walker (two screenshots differ where the humanoid is), physics mode runs, --export writes
# what `blend --bvh` writes, and bad input gets one line and exit 2. Skipped (exit 77) only when
# xvfb-run is missing.
# Usage: viewer_test.sh PATH/TO/gaitspace PATH/TO/png_probe SET.json
if ! command -v xvfb-run >/dev/null; then
  echo "SKIP: xvfb-run is not installed (apt-get install xvfb xauth; scripts/setup.sh does)"
  exit 77
fi
source "$(dirname "$0")/../render/checks.sh"
xvfb() { xvfb-run -a -s '-screen 0 1280x800x24' "$@"; }

shot() {  # shot NAME OUT.png ARGS...: a 1280x800 screenshot after 30 frames
  local name=$1 out=$2
  shift 2
  if xvfb "$bin" view "$set_json" --size 1280x800 --frames 30 --screenshot "$out" "$@" >"$tmp/out" 2>"$tmp/err" &&
     [[ -s $out ]]; then
    ok
  else
    bad "$name: viewer failed"; cat "$tmp/err"
  fi
}

"$bin" view --help >/dev/null && ok || bad "view --help"

shot "normal" "$tmp/a.png" --weights normal=1
shot "tired" "$tmp/b.png" --weights tired=2
# Humanoid: the camera follows it at the centre of the window, right of the panel (x >= 420).
read -r w h chromatic distinct _ < <("$probe" stats "$tmp/a.png" 420 0 1280 800)
[[ "$w x $h" == "1280 x 800" ]] && ok || bad "screenshot is $w x $h"
(( chromatic > 2000 && distinct > 50 )) && ok || bad "humanoid: $chromatic coloured pixels, $distinct colours"
# Panel: ImGui's default dark style draws sliders and the title bar blue.
read -r _ _ _ _ bluish < <("$probe" stats "$tmp/a.png" 0 0 420 800)
(( bluish > 3000 )) && ok || bad "panel: $bluish blue pixels"
differ=$("$probe" diff "$tmp/a.png" "$tmp/b.png" 420 0 1280 800)
(( differ > 500 )) && ok || bad "weights changed only $differ pixels of the view"

shot "physics" "$tmp/p.png" --weights normal=1 --mode both
read -r _ _ chromatic _ _ < <("$probe" stats "$tmp/p.png" 420 0 1280 800)
(( chromatic > 2000 )) && ok || bad "both: $chromatic coloured pixels"

# Export: the panel's code path writes the blend `gaitspace blend --bvh` writes, byte for byte.
xvfb "$bin" view "$set_json" --weights tired=1.5,brisk=-0.5 --frames 2 --screenshot "$tmp/e.png" --export "$tmp/view.bvh" >"$tmp/out" 2>"$tmp/err" &&
  "$bin" blend "$set_json" --weights tired=1.5,brisk=-0.5 --bvh "$tmp/blend.bvh" >/dev/null 2>&1 &&
  cmp -s "$tmp/view.bvh" "$tmp/blend.bvh" && ok || { bad "export: viewer's BVH differs from blend's"; cat "$tmp/err"; }
xvfb "$bin" view "$set_json" --frames 1 --screenshot "$tmp/e.png" --export "$tmp/no/such/dir/x.bvh" >"$tmp/out" 2>"$tmp/err"
code=$?
[[ $code == 2 ]] && grep -q "export" "$tmp/err" && ok || { bad "export to a bad path: exit $code"; cat "$tmp/err"; }

xvfb "$bin" view "$set_json" --weights nosuchgait=1 --screenshot "$tmp/x.png" >"$tmp/out" 2>"$tmp/err"
code=$?
[[ $code == 2 && $(wc -l <"$tmp/err") == 1 ]] && grep -q nosuchgait "$tmp/err" && ok || { bad "unknown weight: exit $code"; cat "$tmp/err"; }

finish viewer

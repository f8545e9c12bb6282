#!/usr/bin/env bash
# The viewer under Xvfb: it opens, a --screenshot shows the humanoid (coloured pixels right of
# the panel) and the panel (ImGui's blue sliders and title bar top-left), the --weights change
# the walker (two screenshots differ where the humanoid is) and so does a slider dragged with the
# mouse, physics mode runs, --export writes what `blend --bvh` writes, and bad input gets one
# line and exit 2. Skipped (exit 77) only when xvfb-run is missing.
# Usage: viewer_test.sh PATH/TO/gaitspace PATH/TO/png_probe SET.json
if ! command -v xvfb-run >/dev/null; then
  echo "SKIP: xvfb-run is not installed (apt-get install xvfb xauth; scripts/setup.sh does)"
  exit 77
fi
source "$(dirname "$0")/../render/checks.sh"
# xvfb COMMAND...: COMMAND under Xvfb with its own exit code and stderr. xvfb-run's own cleanup can
# fail after a command that exits at once ("problem while cleaning up temporary directory", exit
# 5), so its exit code and messages are kept apart ($tmp/xvfb.log).
xvfb() {
  rm -f "$tmp/xvfb.code" "$tmp/xvfb.err"
  xvfb-run -a -s '-screen 0 1280x800x24' bash -c '"$@" 2>"$0.err"; echo $? >"$0.code"' "$tmp/xvfb" "$@" 2>"$tmp/xvfb.log"
  [[ -f $tmp/xvfb.err ]] && cat "$tmp/xvfb.err" >&2
  [[ -f $tmp/xvfb.code ]] || { echo "xvfb-run did not run the command:" >&2; cat "$tmp/xvfb.log" >&2; return 125; }
  return "$(cat "$tmp/xvfb.code")"
}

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

# A crowd of 150 on 2 plausible blends, drawn instanced beside the humanoid: at least 8000 more
# coloured pixels in the view than the humanoid alone (~50 each); the judging is reported on stderr.
shot "crowd" "$tmp/c.png" --weights normal=1 --crowd 150 --crowd-blends 2 --crowd-tries 4
read -r _ _ crowd_pixels _ _ < <("$probe" stats "$tmp/c.png" 420 0 1280 800)
read -r _ _ alone_pixels _ _ < <("$probe" stats "$tmp/a.png" 420 0 1280 800)
(( crowd_pixels > alone_pixels + 8000 )) && ok || bad "crowd: $crowd_pixels coloured pixels vs $alone_pixels alone"
grep -q "crowd: judged 2 of at most 4 blends, 2 plausible" "$tmp/err" && ok || { bad "crowd progress"; cat "$tmp/err"; }

# A slider dragged with the mouse (xdotool through XTEST; Xvfb has no window manager, so the
# window is focused by hand: ImGui 1.86 reads the cursor of a focused window only): the tired
# slider's grab moves to the right end of its row and the verdict of the new weights (tired near
# +2.8, implausible) appears in red; the unclicked run shows neither.
if command -v xdotool >/dev/null; then
  cat >"$tmp/slide.sh" <<'SLIDE'
bin=$1 set_json=$2 out=$3 click=$4
"$bin" view "$set_json" --weights normal=1 --size 1280x800 --frames 240 --screenshot "$out" &
pid=$!
wid=$(xdotool search --sync --name "gaitspace view" | head -1)
if [[ $click == yes ]]; then
  # The window maps before the first frame (the walk is still being built; slow under ASan), and
  # a click before the panel is drawn is lost: click every second until the viewer exits (each
  # click sets the same value).
  while kill -0 "$pid" 2>/dev/null; do
    sleep 1
    { timeout 5 xdotool windowfocus --sync "$wid" mousemove --window "$wid" 260 90 &&  # tired row, near its right end
      sleep 0.3 && timeout 5 xdotool mousedown 1 && sleep 0.3 && timeout 5 xdotool mouseup 1; } >/dev/null 2>&1
  done
fi
wait $pid
SLIDE
  for run in no yes; do
    xvfb bash "$tmp/slide.sh" "$bin" "$set_json" "$tmp/slide_$run.png" "$run" >"$tmp/out" 2>"$tmp/err" && [[ -s $tmp/slide_$run.png ]] ||
      { bad "slider run ($run click) failed"; cat "$tmp/err"; }
  done
  grab() { "$probe" count "$1" 61 133 224 30 200 80 280 100; }  # ImGui's slider grab colour, tired row's right end
  red() { "$probe" count "$1" 255 102 77 40 0 0 410 610; }       # the panel's implausible colour
  (( $(grab "$tmp/slide_no.png") == 0 && $(grab "$tmp/slide_yes.png") > 50 )) && ok ||
    bad "slider grab: $(grab "$tmp/slide_no.png") -> $(grab "$tmp/slide_yes.png") pixels at the right end"
  (( $(red "$tmp/slide_no.png") == 0 && $(red "$tmp/slide_yes.png") > 50 )) && ok ||
    bad "verdict after the drag: $(red "$tmp/slide_no.png") -> $(red "$tmp/slide_yes.png") red pixels"
  differ=$("$probe" diff "$tmp/slide_no.png" "$tmp/slide_yes.png" 420 0 1280 800)
  (( differ > 500 )) && ok || bad "the drag changed only $differ pixels of the walker's view"
else
  bad "xdotool is not installed (apt-get install xdotool; scripts/setup.sh does): the slider is not tested"
fi

# Export: the panel's code path writes what `gaitspace blend --bvh` writes (the judged, cleaned motion), byte for byte.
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

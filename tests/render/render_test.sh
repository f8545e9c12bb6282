#!/usr/bin/env bash
# gaitspace render on the real binary, headless (no DISPLAY): a PNG of the shipped walker's gait
# set shows the humanoid (coloured pixels on the grey floor and dark sky, not a uniform image),
# physics and side-by-side frames render, a video is written when ffmpeg is present (else the
# one-line message), and bad input gets one line and exit 2.
# Usage: render_test.sh PATH/TO/gaitspace PATH/TO/png_probe SET.json
source "$(dirname "$0")/checks.sh"
unset DISPLAY WAYLAND_DISPLAY

humanoid_visible() {  # humanoid_visible NAME FILE: >= 0.5% coloured pixels, many colours
  read -r w h chromatic distinct _ < <("$probe" stats "$2")
  local total=$((w * h))
  if (( chromatic * 200 >= total && distinct > 50 )); then ok; else bad "$1: $chromatic coloured of $total pixels, $distinct colours"; fi
}

run "render --help" 0 "$bin" render --help
run "png kinematic" 0 "$bin" render "$set_json" --weights normal=1 -o "$tmp/k.png" --no-overlays --no-text --size 320x240
humanoid_visible "png kinematic" "$tmp/k.png"
read -r w h _ < <("$probe" stats "$tmp/k.png")
[[ "$w x $h" == "320 x 240" ]] && ok || bad "png size $w x $h, expected 320 x 240"

# The image is of the humanoid, not of the scene alone: another blend changes it.
run "png other weights" 0 "$bin" render "$set_json" --weights tired=2 -o "$tmp/t.png" --no-overlays --no-text --size 320x240
differ=$("$probe" diff "$tmp/k.png" "$tmp/t.png")
(( differ > 200 )) && ok || bad "other weights changed only $differ pixels"

run "png both with overlays" 0 "$bin" render "$set_json" --mode both --at 0.5 -o "$tmp/both.png" --size 480x320
humanoid_visible "png both" "$tmp/both.png"
grep -q "^physics: " "$tmp/out" && ok || bad "both: no physics summary"; cat "$tmp/out"

# Assist off: the walk on its own; the tracker's summary reports no assist at all.
run "png physics unassisted" 0 "$bin" render "$set_json" --mode physics --assist off --at 1 -o "$tmp/off.png" --size 320x240
humanoid_visible "png physics unassisted" "$tmp/off.png"
grep -q "^physics: .*assist 0.00 bw" "$tmp/out" && ok || { bad "assist off: the summary reports assist"; cat "$tmp/out"; }
run "bad assist" 2 "$bin" render "$set_json" -o "$tmp/x.png" --mode physics --assist maybe
one_line_error "bad assist" "--assist"

# A crowd: 120 walkers on 2 plausible blends beside the humanoid, instanced: more than twice as
# many coloured pixels as the humanoid alone, spread over both halves of the picture.
run "png crowd" 0 "$bin" render "$set_json" -o "$tmp/crowd.png" --crowd 120 --crowd-blends 2 --crowd-tries 4 --no-overlays --no-text --size 480x320
grep -qE '^crowd: 120 walkers on 2 plausible blends \(of [0-9]+ judged\), [0-9.]+ ms a frame to pose' "$tmp/out" && ok ||
  { bad "crowd summary line"; cat "$tmp/out"; }
run "png no crowd" 0 "$bin" render "$set_json" -o "$tmp/alone.png" --no-overlays --no-text --size 480x320
read -r _ _ crowd_pixels _ < <("$probe" stats "$tmp/crowd.png")
read -r _ _ alone_pixels _ < <("$probe" stats "$tmp/alone.png")
read -r _ _ left _ < <("$probe" stats "$tmp/crowd.png" 0 0 240 320)
read -r _ _ right _ < <("$probe" stats "$tmp/crowd.png" 240 0 480 320)
(( crowd_pixels > 2 * alone_pixels && left > 500 && right > 500 )) && ok ||
  bad "crowd: $crowd_pixels coloured pixels ($left left, $right right) vs $alone_pixels without"
run "crowd of a clip" 2 "$bin" render "$(dirname "$set_json")/walk_normal.bvh" -o "$tmp/x.png" --crowd 10
one_line_error "crowd of a clip" "--crowd needs a gait set"
run "crowd bad tries" 2 "$bin" render "$set_json" -o "$tmp/x.png" --crowd 10 --crowd-blends 3 --crowd-tries 2
one_line_error "crowd bad tries" "count <= tries"

run "clip input" 0 "$bin" render "$(dirname "$set_json")/walk_normal.bvh" -o "$tmp/clip.png" --size 160x120 --quiet
if command -v ffmpeg >/dev/null; then
  run "mp4" 0 "$bin" render "$set_json" --weights brisk=1 -o "$tmp/walk.mp4" --seconds 1 --size 320x240
  [[ -s $tmp/walk.mp4 ]] && ok || bad "mp4 is empty"
else
  echo "note: ffmpeg not installed, the mp4 output is tested for its message only"
fi
run "mp4 without ffmpeg" 2 env PATH=/nonexistent "$bin" render "$set_json" -o "$tmp/x.mp4"
one_line_error "mp4 without ffmpeg" "x\.mp4: video output needs the ffmpeg program"

run "unknown weight" 2 "$bin" render "$set_json" --weights nosuchgait=1 -o "$tmp/x.png"
one_line_error "unknown weight" "nosuchgait"
run "weights on a clip" 2 "$bin" render "$(dirname "$set_json")/walk_normal.bvh" --weights normal=1 -o "$tmp/x.png"
one_line_error "weights on a clip" "walk_normal\.bvh: --weights applies to a gait set"
run "missing input" 2 "$bin" render "$tmp/none.json" -o "$tmp/x.png"
one_line_error "missing input" "none\.json"
run "bad size" 2 "$bin" render "$set_json" -o "$tmp/x.png" --size big
one_line_error "bad size" "--size"
run "bad mode" 2 "$bin" render "$set_json" -o "$tmp/x.png" --mode ragdoll
one_line_error "bad mode" "--mode"
run "bad output" 2 "$bin" render "$set_json" -o "$tmp/x.avi"
one_line_error "bad output" "x\.avi: unknown output kind"

finish render

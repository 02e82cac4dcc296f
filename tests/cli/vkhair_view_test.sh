#!/usr/bin/env bash
# vkhair view: a scripted run under Xvfb renders N frames validation-clean and
# its screenshot matches `vkhair render` of the same view; without a display
# it fails with a clear message.
# Usage: vkhair_view_test.sh VKHAIR VKHAIR_COMPARE SCENES_DIR
set -u
vkhair=$1 compare=$2 scenes=$3
source "$(dirname "$0")/lib.sh"

if env -u DISPLAY -u WAYLAND_DISPLAY "$vkhair" view "$scenes/fig7_6.json" --frames 1 2>"$tmp/err"; then
  bad "no display: exit 0"
elif grep -q "no display" "$tmp/err"; then ok; else bad "no display: $(cat "$tmp/err")"; fi

if ! command -v xvfb-run >/dev/null; then
  echo "vkhair_view: xvfb-run missing (apt-get install xvfb)"; exit 1
fi
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$scenes/fig7_6.json" --size 160x120 \
     --frames 4 --screenshot "$tmp/view.png" --validate 2>"$tmp/verr"; then ok; else bad "view run: $(cat "$tmp/verr")"; fi
# An unchanged view is rendered once, refined progressively over its 2×2
# samples (fig7_6's antialias), and then only presented again.
if grep -q "still: 1 view(s) refined over 4 sample(s) a pixel, 4 sample frames" "$tmp/verr"; then ok; else bad "static view re-rendered: $(cat "$tmp/verr")"; fi
"$vkhair" render "$scenes/fig7_6.json" --size 160x120 -o "$tmp/render.png" --validate
# Same engine, same view: identical on one driver; the tolerance allows nothing visible.
cat >"$tmp/tol.json" <<'TOL'
{ "maxRmse": 0.002, "maxError": 0.02, "maxFailFraction": 0.0, "failThreshold": 0.02 }
TOL
if "$compare" "$tmp/view.png" "$tmp/render.png" --tolerance "$tmp/tol.json" >/dev/null; then ok; else bad "screenshot differs from render"; fi

# Hair that moves: --play runs the scene's motion live, validation-clean, and
# the view at the end is no longer the scene at rest (the head has turned,
# the hair followed). Wall time sets how far it got, so no exact image.
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$scenes/fig7_9_turn.json" --size 96x96 \
     --play --frames 12 --screenshot "$tmp/play.png" --validate 2>"$tmp/perr" &&
   "$vkhair" render "$scenes/fig7_9_turn.json" --size 96x96 -o "$tmp/rest.png" --validate -q &&
   ! "$compare" "$tmp/play.png" "$tmp/rest.png" --tolerance "$tmp/tol.json" >/dev/null; then ok
else bad "view --play: $(cat "$tmp/perr")"; fi

# A strand model shown on its own, framed by its bounds: the same picture
# as `vkhair render` of it.
lock="$(dirname "$0")/../data/strand_lock.hair"
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$lock" --size 160x120 \
     --frames 4 --screenshot "$tmp/model.png" --validate 2>"$tmp/merr" &&
   "$vkhair" render "$lock" --size 160x120 -o "$tmp/model_render.png" --validate -q &&
   "$compare" "$tmp/model.png" "$tmp/model_render.png" --tolerance "$tmp/tol.json" >"$tmp/mcmp"; then ok; else bad "view MODEL.hair: $(cat "$tmp/merr" "$tmp/mcmp" 2>/dev/null)"; fi

# --compare: the fitted scene, then after two frames its strands under the
# same camera: the screenshot equals `vkhair render` of the strands.
"$vkhair" fit "$lock" -o "$tmp/fit.json" --clusters 2 --texture-resolution 8 --strands-scene "$tmp/fit_s.json" -q
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$tmp/fit.json" --compare "$tmp/fit_s.json" \
     --size 160x120 --frames 6 --switch-at-frame 2 --screenshot "$tmp/cmp.png" --validate 2>"$tmp/cerr" &&
   grep -q "showing $tmp/fit_s.json" "$tmp/cerr" &&
   "$vkhair" render "$tmp/fit_s.json" --size 160x120 -o "$tmp/cmp_render.png" --validate -q &&
   "$compare" "$tmp/cmp.png" "$tmp/cmp_render.png" --tolerance "$tmp/tol.json" >"$tmp/ccmp"; then ok; else bad "view --compare: $(cat "$tmp/cerr" "$tmp/ccmp" 2>/dev/null)"; fi

# Without --size the window is the scene's image scaled to fit 960×720 (and
# 90% of the display): fig7_6's 256² opens at 720², on a 640×480 display at
# 432²; the screenshot is the window's size.
if xvfb-run -a -s "-screen 0 1280x1024x24" "$vkhair" view "$scenes/fig7_6.json" --frames 2 \
     --screenshot "$tmp/fit.png" 2>"$tmp/ferr" && grep -q "a 720x720 window (the scene's 256x256 scaled to fit" "$tmp/ferr" &&
   python3 -c 'import struct,sys; b=open(sys.argv[1],"rb").read(); sys.exit(struct.unpack(">II", b[16:24]) != (720, 720))' "$tmp/fit.png"
then ok; else bad "window fitted to 960x720: $(cat "$tmp/ferr")"; fi
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$scenes/fig7_6.json" --frames 1 2>"$tmp/ferr" &&
   grep -q "a 432x432 window" "$tmp/ferr"; then ok; else bad "window fitted to the display: $(cat "$tmp/ferr")"; fi

# Resizing the window half-way: the swapchain is remade, validation stays
# quiet, and the final screenshot has the new size and equals a render of it.
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$scenes/fig7_6.json" --size 160x120 \
     --frames 6 --resize-to 200x150 --screenshot "$tmp/resized.png" --validate 2>"$tmp/rerr"; then ok; else bad "resize run: $(cat "$tmp/rerr")"; fi
"$vkhair" render "$scenes/fig7_6.json" --size 200x150 -o "$tmp/render200.png" --validate
if "$compare" "$tmp/resized.png" "$tmp/render200.png" --tolerance "$tmp/tol.json" >/dev/null; then ok; else bad "resized screenshot differs"; fi

# Moving, then still: five frames orbit 6° each (a third of the resolution,
# a coarser mesh), then the view holds; the run reports when the full image
# followed, stays validation-clean, and its screenshot equals a render at the
# orbit's end (azimuth 30°; the spin accumulates in float, hence the slack).
# Eight frames: the run goes on past them until the view has refined (on a
# virtual display 150 frames could pass within the 0.1 s before refining).
if xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$scenes/fig7_6.json" --size 160x120 \
     --frames 8 --spin 6 --spin-frames 5 --screenshot "$tmp/spun.png" --validate 2>"$tmp/serr"; then ok; else bad "spin run: $(cat "$tmp/serr")"; fi
if grep -q "moving: [1-9][0-9]* frames" "$tmp/serr" && grep -q "full resolution .* s after the camera stopped, all 4 samples .* s after" "$tmp/serr"; then ok; else bad "spin run did not move and refine: $(cat "$tmp/serr")"; fi
"$vkhair" render "$scenes/fig7_6.json" --size 160x120 --azimuth 30 --elevation 10 --distance 2.4 \
  --target 0,0,0 --fov 40 -o "$tmp/render30.png" --validate
cat >"$tmp/tol_spin.json" <<'TOL'
{ "maxRmse": 0.004, "maxError": 0.25, "maxFailFraction": 0.003, "failThreshold": 0.02 }
TOL
if "$compare" "$tmp/spun.png" "$tmp/render30.png" --tolerance "$tmp/tol_spin.json" >"$tmp/scmp"; then ok; else bad "spun screenshot differs: $(cat "$tmp/scmp")"; fi

# The scene file reloads by itself when it changes: the edited scene is
# rendered (the screenshot equals a render of the new file), and a broken edit
# keeps the last good scene with a positioned error.
cp "$scenes/fig7_6.json" "$tmp/live.json"
# The viewer must still run when the edit lands: an unchanged view is only
# presented again, about 1 500 times a second here, so 600 frames were over
# in 0.4 s and a loaded machine edited the file after the viewer had quit;
# 6 000 leave seconds. Should the viewer still have quit before the edit (a
# machine much faster, or the test itself stalled), the run is made again
# with four times the frames, the file not yet edited: a run that came too
# fast or stalled is tried again, not failed.
reload_run() { # EDIT-COMMAND LOG SHOT
  local frames=6000
  for _ in 1 2 3; do
    (xvfb-run -a -s "-screen 0 640x480x24" "$vkhair" view "$tmp/live.json" --size 160x120 \
       --frames "$frames" --screenshot "$3" --validate 2>"$2") &
    local pid=$!
    # Edit only once the viewer watches the file (start-up may be slow on CI).
    for _ in $(seq 300); do grep -q "watching" "$2" 2>/dev/null && break; sleep 0.1; done
    sleep 0.3
    if ! kill -0 "$pid" 2>/dev/null || grep -q "vkhair view: wrote" "$2" 2>/dev/null; then
      wait $pid
      echo "vkhair_view: the viewer quit before the edit after $frames frames; again with more" >&2
      frames=$((frames * 4))
      continue
    fi
    eval "$1"
    wait $pid
    return
  done
  bad "the viewer quit before every edit"
}
reload_run "sed -i 's/\"repeatLength\": 0.6/\"repeatLength\": 0.3/' \"\$tmp/live.json\"" "$tmp/live.log" "$tmp/live.png"
"$vkhair" render "$tmp/live.json" --size 160x120 -o "$tmp/live_render.png" --validate
if grep -q "vkhair view: reloaded" "$tmp/live.log" && grep -q "still: 2 view(s) refined over 4 sample(s) a pixel, 8 sample frames" "$tmp/live.log"; then ok; else bad "no reload on change: $(cat "$tmp/live.log")"; fi
if "$compare" "$tmp/live.png" "$tmp/live_render.png" --tolerance "$tmp/tol.json" >/dev/null; then ok; else bad "reloaded view differs from a render of the new file"; fi
reload_run "echo '{ \"format\": ' > \"\$tmp/live.json\"" "$tmp/broken.log" "$tmp/kept.png"
if grep -q "live.json:[0-9]*:[0-9]*: .*(keeping the last good scene)" "$tmp/broken.log"; then ok; else bad "broken edit: $(cat "$tmp/broken.log")"; fi
if "$compare" "$tmp/kept.png" "$tmp/live_render.png" --tolerance "$tmp/tol.json" >/dev/null; then ok; else bad "broken edit did not keep the last good scene"; fi

finish vkhair_view

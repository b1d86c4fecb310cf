#!/bin/sh
# Render a particle city model to a PNG without a display:
#   tools/pvbatch/render.sh city.h5.xmf city.png [WIDTH HEIGHT]
# Needs pvbatch (Debian paraview + python3-paraview) and xvfb-run (xvfb).
# Here, about one pvbatch start in four under xvfb-run failed with "bad X
# server connection" (a start-up race of Xvfb under load), so a failed
# render is retried twice.
set -u
here=$(cd "$(dirname "$0")" && pwd)
for attempt in 1 2 3; do
  if xvfb-run -a -s "-screen 0 1920x1080x24" pvbatch "$here/render_particles.py" "$@"; then
    exit 0
  fi
  echo "render.sh: pvbatch failed (attempt $attempt of 3)" >&2
  sleep 1
done
exit 1

#!/bin/sh
# Build the reference shared library libref.so from a subset of libstokes + ref_driver.c.
# Usage: scripts/reference/build.sh [WORKDIR]   (default /work/ftref)
# Needs: gcc, liblapack-dev, libblas-dev (apt-get install -y gcc liblapack-dev libblas-dev)
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=${1:-/work/ftref}
MIRROR=${LIBSTOKES_GIT:-/work/.mirror/kichiki+libstokes/repo}
mkdir -p "$WORK/build/inc"
if [ ! -d "$WORK/libstokes/src" ]; then
  git clone -q "$MIRROR" "$WORK/libstokes"
fi
SRC="$WORK/libstokes/src"
: > "$WORK/build/config.h"          # matrix.c includes ../config.h; empty => local BLAS loops
git -C "$WORK/libstokes" rev-parse HEAD > "$WORK/build/libstokes.commit"
FILES="stokes.c ewald.c non-ewald.c f.c ft.c fts.c two-body-res.c twobody.c
 XA.c YA.c YB.c XC.c YC.c XG.c YG.c YH.c XM.c YM.c ZM.c XP.c XQ.c
 twobody-slip.c XA-slip.c YA-slip.c YB-slip.c XC-slip.c YC-slip.c XG-slip.c YG-slip.c
 YH-slip.c XM-slip.c YM-slip.c ZM-slip.c minv-poly.c matrix.c dgetri_c.c bench.c"
OBJS=""
for f in $FILES; do
  o="$WORK/build/$(basename "$f" .c).o"
  gcc -O2 -fPIC -ffp-contract=off -I"$HERE" -I"$SRC" -I"$WORK/build/inc" -c "$SRC/$f" -o "$o"
  OBJS="$OBJS $o"
done
gcc -O2 -fPIC -ffp-contract=off -I"$HERE" -I"$SRC" -c "$HERE/ref_driver.c" -o "$WORK/build/ref_driver.o"
gcc -shared -Wl,--no-undefined -o "$WORK/build/libref.so" $OBJS "$WORK/build/ref_driver.o" -llapack -lblas -lm
echo "built $WORK/build/libref.so from libstokes $(cat "$WORK/build/libstokes.commit")"

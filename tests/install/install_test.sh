#!/usr/bin/env bash
# The install test (ctest -L install): `cmake --install` of the build tree into a temporary prefix,
# which is then moved; examples/consumer is configured and built against the moved prefix and run
# on a vendored depth capture (segments and grasps printed) and on a PCD; the installed CLI runs
# `detect` on a PCD with the PCL backend and `view` on a run folder; Python imports the installed
# module. LD_DEBUG=libs lists
# every object a program loads: none may come from the build tree, and the PCL modules must come
# from the moved prefix, as they would once the build tree is deleted.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR LIBDIR [cmake arguments for the consumer...]
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
libdir=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/pushgrasp_install_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() {
  echo "install_test: $*" >&2
  exit 1
}

cmake --install "$build" --prefix "$work/staged" > "$work/install.log"
mv "$work/staged" "$work/prefix"
prefix=$work/prefix
echo "installed: $(du -sh "$prefix" | cut -f1), $(find "$prefix" -type f | wc -l) files"
for f in bin/pushgrasp "$libdir"/pushgrasp/libpushgrasp_io_pcl.so \
  "$libdir"/pushgrasp/libpushgrasp_reference_pcl.so \
  "$libdir"/cmake/pushgrasp/pushgrasp-config.cmake \
  "$libdir"/cmake/pushgrasp/pushgrasp-config-version.cmake include/pushgrasp/core/types.h \
  include/pushgrasp/io/module_loader.h share/pushgrasp/config/scenarios/pile.yaml \
  share/pushgrasp/data/teach_in/sweep_grasp.yaml share/doc/pushgrasp/LICENSE \
  share/doc/pushgrasp/data/real/pcl/LICENSE.txt; do
  test -e "$prefix/$f" || fail "$f is not installed"
done

# Every shared object the program loaded ("calling init: PATH"); none from the build tree.
check_loaded() {
  local log=$1
  shift
  if grep -q "calling init: $build/" "$log"; then
    fail "$(grep "calling init: $build/" "$log" | head -3) (loaded from the build tree)"
  fi
  for module in "$@"; do
    grep -q "calling init: $prefix/$libdir/pushgrasp/$module" "$log" ||
      fail "$module not loaded from $prefix/$libdir/pushgrasp"
  done
}

cmake -S "$src/examples/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" "$@" \
  > "$work/configure.log" || { cat "$work/configure.log"; fail "the consumer does not configure"; }
cmake --build "$work/consumer" > "$work/build.log" ||
  { cat "$work/build.log"; fail "the consumer does not build"; }

frame=frame_20121214T142255.814212
seq=$src/data/real/pcl/grabber_sequences
LD_DEBUG=libs "$work/consumer/pushgrasp_consumer" "$seq/tiff/${frame}_depth.tiff" \
  "$seq/intrinsics/$frame.xml" > "$work/consumer.out" 2> "$work/consumer.ld"
cat "$work/consumer.out"
grep -Eq "S1 ok, [1-9][0-9]* segments" "$work/consumer.out" || fail "the consumer found no segment"
grep -q "^segment 1: " "$work/consumer.out" || fail "the consumer printed no segment"
check_loaded "$work/consumer.ld"

mug=$src/data/real/pcl/table_scene_mug_stereo_textured.pcd
LD_DEBUG=libs "$work/consumer/pushgrasp_consumer" "$mug" > "$work/mug.out" 2> "$work/mug.ld"
grep -Eq "S1 ok, [1-9][0-9]* segments" "$work/mug.out" ||
  fail "the consumer found no segment on $mug"
check_loaded "$work/mug.ld" libpushgrasp_io_pcl.so

LD_DEBUG=libs "$prefix/bin/pushgrasp" detect "$mug" --backend pcl --json > "$work/detect.json" \
  2> "$work/detect.ld" ||
  fail "the installed pushgrasp detect failed: $(grep -v '^ *[0-9]*:' "$work/detect.ld")"
grep -q '"segments"' "$work/detect.json" || fail "pushgrasp detect printed no segments"
check_loaded "$work/detect.ld" libpushgrasp_io_pcl.so libpushgrasp_reference_pcl.so

# `view` from the moved prefix: three.js and the viewer are compiled in, nothing is read from the
# source or build tree (a one-step run folder whose frame is missing).
mkdir -p "$work/run"
echo '{"type":"decision","action":0,"decision":"stop","stop":"workspace_empty","reason":"empty"}' \
  > "$work/run/log.jsonl"
LD_DEBUG=libs "$prefix/bin/pushgrasp" view "$work/run" --quiet > "$work/view.out" 2> "$work/view.ld" ||
  fail "the installed pushgrasp view failed: $(grep -v '^ *[0-9]*:' "$work/view.ld")"
grep -q 'import \* as THREE from "data:text/javascript;base64,' "$work/run/replay.html" ||
  fail "the installed pushgrasp view wrote a page without three.js"
check_loaded "$work/view.ld"

# The Python module, when built ($PUSHGRASP_PYTHON, the interpreter it was built for): imported from
# the moved prefix, reading the PCD through the PCD module.
if [ -n "${PUSHGRASP_PYTHON:-}" ]; then
  python_dir=$prefix/lib/python3/dist-packages
  compgen -G "$python_dir/pushgrasp*.so" > /dev/null || fail "no Python module in $python_dir"
  PYTHONPATH=$python_dir LD_DEBUG=libs "$PUSHGRASP_PYTHON" -c \
    'import sys, pushgrasp; print("python load_pcd:", pushgrasp.load_pcd(sys.argv[1]).shape)' \
    "$mug" > "$work/python.out" 2> "$work/python.ld" ||
    fail "python3 cannot use the installed module: $(grep -v '^ *[0-9]*:' "$work/python.ld")"
  cat "$work/python.out"
  grep -q "(480, 640, 3)" "$work/python.out" || fail "load_pcd gave $(cat "$work/python.out")"
  check_loaded "$work/python.ld" libpushgrasp_io_pcl.so
fi
echo "install_test: ok"

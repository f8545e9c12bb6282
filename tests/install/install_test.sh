#!/usr/bin/env bash
# The installed library (issue 17, ctest install.consumer): `cmake --install` of this build into
# a fresh prefix, then
#   1. the public headers: every installed header is in the umbrella gaitspace/gaitspace.h and
#      starts with its documentation comment, no internal header is installed, and the umbrella
#      compiles on its own from the prefix (so no public header includes an internal one);
#   2. tests/install/consumer built out of tree with find_package(gaitspace CONFIG) and run on
#      two shared takes: its set equals `gaitspace fit`'s, its blend `gaitspace blend --feet
#      raw`'s (bytes), its verdict and reasons `gaitspace check --controller none`'s; its crowd runs;
#   3. the same program built with pkg-config alone, writing the same bytes.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR SHARED_DATA
set -euo pipefail
build=$(realpath "$1") src=$(realpath "$2") data=$(realpath "$3")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install: FAIL: $*" >&2; exit 1; }
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
inc=$prefix/include umbrella=$prefix/include/gaitspace/gaitspace.h
[[ -f $umbrella ]] || fail "no umbrella header $umbrella"

# 1. Public headers.
n=0
while read -r h; do
  name=${h#./}
  [[ $name == gaitspace/gaitspace.h ]] && continue
  # controllers/ and experiments/ install under gaitspace/ and are included without it.
  case $name in gaitspace/controllers/* | gaitspace/experiments/*) name=${name#gaitspace/} ;; esac
  grep -qxF "#include \"$name\"" "$umbrella" || fail "$name is installed but not in the umbrella"
  head -1 "$inc/${h#./}" | grep -q '^// ' || fail "$name does not start with its documentation comment"
  n=$((n + 1))
done < <(cd "$inc" && find . -name '*.h' | sort)
listed=$(grep -c '^#include "' "$umbrella")
[[ $n == "$listed" ]] || fail "the umbrella includes $listed headers, $n are installed"
internal=0
for h in "$src"/src/gaitspace/*/*.h "$src"/controllers/*.h "$src"/experiments/*.h; do
  rel=${h#"$src"/}
  name=${rel#src/}
  case $rel in src/gaitspace/render/*) continue ;; esac  # render is not installed at all
  if ! grep -qxF "#include \"$name\"" "$src/src/gaitspace/gaitspace.h"; then
    internal=$((internal + 1))
    case $name in controllers/* | experiments/*) dest=$inc/gaitspace/$name ;; *) dest=$inc/$name ;; esac
    [[ ! -e $dest ]] || fail "the internal header $name is installed"
  fi
done
echo "install: $n public headers (all in the umbrella, documented), $internal internal ones not installed"
echo '#include "gaitspace/gaitspace.h"' >"$tmp/umbrella.cc"
g++ -std=c++20 -fsyntax-only -I"$inc" -I"$inc/gaitspace" -I/usr/include/eigen3 "$tmp/umbrella.cc" ||
  fail "the umbrella does not compile from the installed tree alone"

# 2. The CMake package.
cmake -S "$src/tests/install/consumer" -B "$tmp/cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/cmake" >/dev/null
b2=$data/bandai-namco-walk
a=$b2/dataset-2_walk_normal_001.bvh b=$b2/dataset-2_walk_elderly_001.bvh weights=elderly=1.5
mkdir "$tmp/out_cmake" "$tmp/out_pc"
"$tmp/cmake/consumer" "$a" "$b" normal elderly "$weights" "$tmp/out_cmake" >"$tmp/cmake.txt"
tool=$prefix/bin/gaitspace
"$tool" fit "$a" "$b" -o "$tmp/set.json" >/dev/null
cmp "$tmp/set.json" "$tmp/out_cmake/set.json" || fail "the consumer's set differs from gaitspace fit's"
"$tool" blend "$tmp/set.json" --weights "$weights" --feet raw --bvh "$tmp/blend.bvh" >/dev/null
cmp "$tmp/blend.bvh" "$tmp/out_cmake/blend.bvh" || fail "the consumer's blend differs from gaitspace blend's"
"$tool" check "$tmp/set.json" --weights "$weights" --controller none --cycles 4 --json >"$tmp/check.json" || true
python3 - "$tmp/check.json" "$tmp/cmake.txt" <<'PY' || fail "the consumer's verdict differs from gaitspace check's"
import json, sys
check = json.load(open(sys.argv[1]))
lines = open(sys.argv[2]).read().splitlines()
want = ["verdict: " + check["verdict"]] + ["  reason: " + r for r in check["reasons"]]
got = [l for l in lines if l.startswith("verdict: ") or l.startswith("  reason: ")]
print("install: consumer verdict", got, "== check" if got == want else "!= check " + str(want))
sys.exit(0 if got == want else 1)
PY
grep -q '^crowd: 1000 characters x 60 frames' "$tmp/cmake.txt" || fail "the consumer's crowd did not run"

# 3. pkg-config alone.
flags=$(PKG_CONFIG_PATH=$prefix/lib/pkgconfig pkg-config --cflags --libs gaitspace)
g++ -std=c++20 -O2 "$src/tests/install/consumer/consumer.cc" $flags -o "$tmp/consumer_pc"
"$tmp/consumer_pc" "$a" "$b" normal elderly "$weights" "$tmp/out_pc" >"$tmp/pc.txt"
cmp "$tmp/out_cmake/set.json" "$tmp/out_pc/set.json" || fail "the pkg-config build's set differs"
cmp "$tmp/out_cmake/blend.bvh" "$tmp/out_pc/blend.bvh" || fail "the pkg-config build's blend differs"
cat "$tmp/cmake.txt"
echo "install: CMake package and pkg-config consumers agree with the tool"

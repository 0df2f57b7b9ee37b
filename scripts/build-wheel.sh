#!/usr/bin/env bash
# Builds the self-contained wheel and the sdist into dist/: python -m build makes both from the source
# tree (the wheel reuses the CMake build that `pip install .` made, build/python/<tag>), then auditwheel (from PyPI,
# pinned, in a venv of its own under build/wheel/) copies the shared libraries the extension needs into the wheel
# and tags it manylinux_<glibc>_x86_64 after this machine's glibc (Debian 12: manylinux_2_36). Checks the result:
# the tag, no library outside the wheel but the policy's system ones, no OpenCV module beyond core, imgproc,
# calib3d (and the two calib3d links), the sdist's contents, the size under 40 MB. Prints the bundled libraries.
# dist/ gets the two files only when every step and check passed.
set -euo pipefail
cd "$(dirname "$0")/.."

die() {
  echo "build-wheel: error: $*" >&2
  exit 1
}

MAX_MB=40

[ "$(uname -m)" = x86_64 ] || die "the wheel is built for x86_64; this machine is $(uname -m)"
glibc=$(getconf GNU_LIBC_VERSION | awk '{print $2}')  # "2.36" on Debian 12
[[ "$glibc" =~ ^([0-9]+)\.([0-9]+)$ ]] || die "cannot read this machine's glibc version (getconf: '$glibc')"
plat_major=${BASH_REMATCH[1]}
plat_minor=${BASH_REMATCH[2]}
plat="manylinux_${plat_major}_${plat_minor}_x86_64"

bash scripts/install-deps.sh build
# scikit-build-core configures build/python/<tag> afresh when the build environment moved (from setup.sh's isolated
# pip build to this venv): through ccache, with the same compile commands as setup.sh (the same pybind11), every
# object then comes from the cache.
source scripts/ccache.sh
work=build/wheel
tools=$(bash scripts/build-tools.sh wheel) || die "could not make the build tools' venv"
# The pybind11 that scripts/setup.sh compiled against: the same compile commands, every object from ccache.
pybind11=$(bash scripts/build-tools.sh pybind11) || die "could not make the pybind11 venv"
pybind11_dir=$("$pybind11/bin/python" -m pybind11 --cmakedir)

raw=$work/raw
out=$work/out
rm -rf "$raw" "$out" "$work/probe" "$work/no-glx"
mkdir -p "$raw" "$out"

# The sdist and the wheel, both from the source tree (so the wheel reuses build/python/<tag>). No build isolation:
# the backend and pybind11 come pinned from the tools venv, and scripts/setup.sh compiles against the same pybind11,
# so after it (or a first run) nothing is compiled again.
echo "build-wheel: python -m build --sdist --wheel (reusing build/python/)"
start=$SECONDS
"$tools/bin/python" -m build --no-isolation --sdist --wheel --outdir "$raw" \
  -C cmake.define.pybind11_DIR="$pybind11_dir" . > "$work/build.log" 2>&1 \
  || { tail -40 "$work/build.log" >&2; die "python -m build failed (whole log: $work/build.log)"; }
echo "build-wheel: built in $((SECONDS - start)) s"
shopt -s nullglob
wheels=("$raw"/bestpick-*-linux_x86_64.whl)
sdists=("$raw"/bestpick-*.tar.gz)
[ ${#wheels[@]} -eq 1 ] && [ ${#sdists[@]} -eq 1 ] || die "expected one wheel and one sdist in $raw, got: $(ls "$raw")"
wheel=${wheels[0]}
sdist=${sdists[0]}

# The extension links OpenCV's core, imgproc and calib3d (calib3d brings features2d and flann), PNG through
# libpng: never imgcodecs, whose Debian build pulls in GDAL, HDF5, MariaDB, curl and more.
core_so=$(unzip -Z1 "$wheel" | grep '^bestpick/_core\..*\.so$') || die "no bestpick/_core*.so in $wheel"
unzip -q -o "$wheel" "$core_so" -d "$work/probe"
needed=$(readelf -d "$work/probe/$core_so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
echo "build-wheel: the extension's own links: $(echo "$needed" | tr '\n' ' ')"
extra_cv=$(echo "$needed" | grep '^libopencv_' | grep -v '^libopencv_\(core\|imgproc\|calib3d\|features2d\|flann\)\.' || true)
[ -z "$extra_cv" ] || die "the extension links OpenCV modules beyond core, imgproc and calib3d: $extra_cv"

# Debian's OpenCV core links libGLX for its OpenGL interop (cv::ogl), which bestpick never calls; the real libGLX
# needs libX11, which the manylinux policy counts as a system library but a minimal or headless system lacks. The
# wheel gets a stand-in with the three functions OpenCV core imports, each answering "no context, no display,
# no function" (NULL); the build stops if OpenCV core imports any other GLX function.
cv_core=$(ldconfig -p | awk '/libopencv_core\.so\.[0-9]+ .*x86-64/ && !found {found = $NF} END {print found}')
[ -n "$cv_core" ] || die "libopencv_core not found by ldconfig"
glx=$(nm -D --undefined-only "$cv_core" | awk '$2 ~ /^glX/ {print $2}' | sort | tr '\n' ' ')
expected="glXGetCurrentContext glXGetCurrentDisplay glXGetProcAddressARB "
if [ -n "$glx" ]; then
  [ "$glx" = "$expected" ] || die "$cv_core imports GLX functions '$glx', the stand-in has '$expected'"
  mkdir -p "$work/no-glx"
  cat > "$work/no-glx/glx.c" <<'EOF'
/* bestpick's stand-in for libGLX.so.0 in the wheel (scripts/build-wheel.sh): no current context, no display,
   no functions. OpenCV core calls these only from its OpenGL interop, which bestpick never uses. */
#include <stddef.h>
void *glXGetCurrentContext(void) { return NULL; }
void *glXGetCurrentDisplay(void) { return NULL; }
void (*glXGetProcAddressARB(const unsigned char *name))(void) { (void)name; return NULL; }
EOF
  cc -shared -fPIC -O2 -Wl,-soname,libGLX.so.0 -o "$work/no-glx/libGLX.so.0" "$work/no-glx/glx.c"
  export AUDITWHEEL_LD_LIBRARY_PATH="$PWD/$work/no-glx"
fi

echo "build-wheel: auditwheel repair --plat $plat"
export PATH="$PWD/$tools/bin:$PATH"  # auditwheel runs the venv's patchelf
"$tools/bin/auditwheel" repair --plat "$plat" --only-plat -w "$out" "$wheel" > "$work/repair.log" 2>&1 \
  || { cat "$work/repair.log" >&2; die "auditwheel repair failed"; }
repaired=("$out"/bestpick-*-"$plat".whl)
[ ${#repaired[@]} -eq 1 ] || die "auditwheel made no $plat wheel: $(ls "$out")"
repaired=${repaired[0]}

"$tools/bin/auditwheel" show "$repaired" > "$work/show.log" 2>&1 || { cat "$work/show.log" >&2; die "auditwheel show failed"; }
# auditwheel show names the most compatible tag the wheel's symbol versions allow; it must be $plat or an older
# glibc's (Debian 12's libraries use nothing newer than glibc 2.35). The wheel keeps the tag of the glibc it was
# built and tested on.
shown=$(tr '\n' ' ' < "$work/show.log" | sed -n 's/.*consistent with the following platform tag: *"*manylinux_\([0-9]*\)_\([0-9]*\)_x86_64.*/\1 \2/p')
read -r shown_major shown_minor <<< "${shown:-0 999}"
[ "$shown_major" -eq "$plat_major" ] && [ "$shown_minor" -le "${plat_minor}" ] \
  || { cat "$work/show.log" >&2; die "auditwheel show does not confirm $plat"; }
if grep -q "external shared libraries are required" "$work/show.log"; then
  cat "$work/show.log" >&2
  die "the repaired wheel still needs libraries outside it and outside the policy's system list"
fi

bundled=$(unzip -Z1 "$repaired" | sed -n 's|^bestpick\.libs/||p' | grep . | sort)
for unwanted in libopencv_imgcodecs libgdal libhdf5 libmariadb libcurl; do
  ! grep -q "^$unwanted" <<< "$bundled" || die "the wheel bundles $unwanted: $(echo "$bundled" | tr '\n' ' ')"
done
extra_cv=$(echo "$bundled" | grep '^libopencv_' | grep -v '^libopencv_\(core\|imgproc\|calib3d\|features2d\|flann\)-' || true)
[ -z "$extra_cv" ] || die "the wheel bundles OpenCV modules beyond core, imgproc and calib3d: $extra_cv"
grep -q '^bestpick/data/demo_pile/scene\.json$' <<< "$(unzip -Z1 "$repaired")" || die "the demo's data is not in the wheel"

# The sdist: the sources, the data and the build files, no build trees or venvs.
listing=$(tar -tzf "$sdist")
top=$(basename "$sdist" .tar.gz)
for path in pyproject.toml CMakeLists.txt cmake/Dependencies.cmake src/CMakeLists.txt include/bestpick python/CMakeLists.txt \
  python/src/module.cpp python/bestpick/__init__.py data/demo_pile/scene.json README.md; do
  grep -q "^$top/$path" <<< "$listing" || die "the sdist lacks $path"
done
! grep -q "^$top/\(build\|\.venv\|dist\)/" <<< "$listing" || die "the sdist holds a build tree, a venv or dist/"

bytes=$(stat -c %s "$repaired")
mb=$(awk -v b="$bytes" 'BEGIN {printf "%.1f", b / 1048576}')
[ "$bytes" -lt $((MAX_MB * 1048576)) ] || die "the wheel is $mb MB, over the $MAX_MB MB goal"

# Into dist/, both or neither: an older bestpick wheel or sdist there goes.
mkdir -p dist
rm -f dist/.bestpick-*.tmp
cp "$repaired" "dist/.$(basename "$repaired").tmp"
cp "$sdist" "dist/.$(basename "$sdist").tmp"
rm -f dist/bestpick-*.whl dist/bestpick-*.tar.gz
mv "dist/.$(basename "$repaired").tmp" "dist/$(basename "$repaired")"
mv "dist/.$(basename "$sdist").tmp" "dist/$(basename "$sdist")"

echo "build-wheel: dist/$(basename "$repaired") ($mb MB; $(unzip -Z1 "$repaired" | wc -l) files)"
echo "build-wheel: dist/$(basename "$sdist") ($(awk -v b="$(stat -c %s "$sdist")" 'BEGIN {printf "%.1f", b / 1048576}') MB)"
echo "build-wheel: bundled libraries (bestpick.libs/): compressed in the wheel, installed"
unzip -Zl "$repaired" | awk '$NF ~ /^bestpick\.libs\/./ {sub("bestpick.libs/", "", $NF); printf "  %-40s %6.2f MB %6.2f MB\n", $NF, $6 / 1048576, $4 / 1048576}'
unzip -Zl "$repaired" | awk -v core="$core_so" '$NF == core {printf "  and the extension %s: %.2f MB, %.2f MB\n", $NF, $6 / 1048576, $4 / 1048576}'

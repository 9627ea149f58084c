#!/usr/bin/env bash
# The installed package, tested as its users use it: installs niff with a static
# (KIND=static) or shared (KIND=shared) libniff into a temporary prefix, then
# builds tests/package/consumer.c against the installed files only, with
# pkg-config and with CMake's find_package(niff), and runs it. Also checks what
# the install holds: only the public niff_* symbols exported by a shared
# libniff, an installed `niff` that finds its library through RUNPATH ($ORIGIN)
# even after the prefix is moved, and pkg-config flags that link a static
# libniff without --static. Where the tree was built with PNG export (libspng),
# the consumer takes a PNG-encoding path (a textured glTF export) without
# naming libspng itself: a static libniff links only if niff.pc (Requires) and
# niffConfig.cmake (niff::spng) pass libspng on; and find_package(niff) must
# fail with a clear message where libspng cannot be found.
#
#   bash tests/package/run.sh static|shared [BUILD_DIR]
#
# With BUILD_DIR (a configured and built tree of that kind; .ci/run passes the
# ones of its earlier stages) that tree is installed with
# `cmake --install BUILD_DIR --prefix TMP`; without, niff is built here first.
set -euo pipefail

kind=${1:-}
build=${2:-}
case "$kind" in
    static) shared=OFF ;;
    shared) shared=ON ;;
    *) echo "usage: $0 static|shared [BUILD_DIR]" >&2; exit 2 ;;
esac
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/niff_package_XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "package test ($kind): $*" >&2; exit 1; }
step() { echo "-- $kind: $*"; }

if [[ -z $build ]]; then
    step "build"
    build=$work/build
    cmake -S "$src" -B "$build" -DBUILD_SHARED_LIBS="$shared" -DCMAKE_BUILD_TYPE=Release \
        -DNIFF_WERROR=ON -DNIFF_BUILD_TESTS=OFF -DNIFF_BUILD_BENCH=OFF \
        >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
    cmake --build "$build" -j2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }
else
    built_shared=$(sed -n 's/^BUILD_SHARED_LIBS:[A-Z]*=//p' "$build/CMakeCache.txt")
    [[ ${built_shared^^} == "$shared" || ( $shared == OFF && -z $built_shared ) ]] ||
        fail "$build was configured with BUILD_SHARED_LIBS='$built_shared'"
fi
# The tree has PNG export where CMakeLists.txt found libspng (its NIFF_PNG condition).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
png=no
if [[ $(cache NIFF_PNG) == ON && $(cache NIFF_SPNG_LIBRARY) != *NOTFOUND* &&
    $(cache NIFF_SPNG_INCLUDE_DIR) != *NOTFOUND* && -n $(cache NIFF_SPNG_LIBRARY) ]]; then
    png=yes
fi
# CI installs libspng-dev: there the PNG half of this test must run, not vanish.
[[ $png == yes || ${CI:-} != true ]] || fail "$build has no PNG export (libspng) under CI"
step "PNG export (libspng): $png"

step "install into a temporary prefix"
# The prefix differs from the one the tree was configured with, as with any --prefix.
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" ||
    { cat "$work/install.log"; exit 1; }

prefix=$work/prefix
pc=$(find "$prefix" -name niff.pc)
[[ -n "$pc" ]] || fail "no niff.pc installed"
libdir=$(dirname "$(dirname "$pc")")
export PKG_CONFIG_PATH=$(dirname "$pc")
arm=$src/examples/arm.niff

# Whether a static or a shared library came out is what this run is about.
if [[ $kind == shared ]]; then
    [[ -e $libdir/libniff.so && ! -e $libdir/libniff.a ]] || fail "want libniff.so only in $libdir"
else
    [[ -e $libdir/libniff.a && ! -e $libdir/libniff.so ]] || fail "want libniff.a only in $libdir"
fi

# The loader must not find libniff anywhere but where each check points it.
unset LD_LIBRARY_PATH
run() { # run NAME PROGRAM [ENV...]: the consumer must print "ok ..." and exit 0
    local name=$1 prog=$2 out
    shift 2
    out=$(env "$@" "$prog" "$arm") || fail "$name: exit $? ($out)"
    [[ $out == "ok libniff "*", png $png" ]] || fail "$name: printed '$out' (want png $png)"
    echo "   $name: $out"
}

step "pkg-config: cc consumer.c \$(pkg-config --cflags --libs niff)"
[[ $(pkg-config --variable=prefix niff) == "$prefix" ]] ||
    fail "niff.pc's prefix is '$(pkg-config --variable=prefix niff)', not the install's $prefix"
libs=" $(echo $(pkg-config --libs niff)) " # one space between words and around them
# A static libniff's own dependencies (libm; libspng when built with PNG export) are on the
# plain link line; a shared one records them itself.
[[ $libs == " -L$libdir -lniff "* ]] || fail "pkg-config --libs: '$libs'"
if [[ $kind == static ]]; then
    [[ $libs == *" -lm "* ]] || fail "pkg-config --libs has no -lm: '$libs'"
else
    [[ $libs == " -L$libdir -lniff " ]] || fail "pkg-config --libs: '$libs'"
fi
# shellcheck disable=SC2046 # the flags are words
cc -std=c11 -Wall -Wextra -Wpedantic -Werror "$src/tests/package/consumer.c" \
    $(pkg-config --cflags --libs niff) -o "$work/consumer_pc" || fail "pkg-config link: '$libs'"
if [[ $kind == shared ]]; then
    run pkg-config "$work/consumer_pc" LD_LIBRARY_PATH="$libdir"
else
    run pkg-config "$work/consumer_pc"
    # shellcheck disable=SC2046
    cc -std=c11 -static-libgcc "$src/tests/package/consumer.c" \
        $(pkg-config --static --cflags --libs niff) -o "$work/consumer_pc_static" ||
        fail "pkg-config --static link: '$(echo $(pkg-config --static --libs niff))'"
    run "pkg-config --static" "$work/consumer_pc_static"
fi

# libspng (checked after the links, which fail first without it): on the plain link line of
# a static libniff, and with --static for either kind, with everything a static link of
# libspng itself needs (its own module's --static flags).
static_libs=" $(echo $(pkg-config --static --libs niff)) "
if [[ $png == yes ]]; then
    [[ $kind == shared || $libs == *" -lspng "* ]] || fail "pkg-config --libs has no -lspng: '$libs'"
    [[ $static_libs == *" -lspng "* ]] || fail "pkg-config --static --libs: '$static_libs'"
    if grep -q '^Requires.*spng' "$pc"; then
        for w in $(pkg-config --static --libs spng); do
            [[ $static_libs == *" $w "* ]] || fail "pkg-config --static --libs lacks libspng's $w"
        done
    fi
elif grep -q spng "$pc"; then
    fail "niff.pc names libspng, but the tree has no PNG export"
fi
echo "   pkg-config --libs:$libs| --static:$static_libs"

step "CMake: find_package(niff) and niff::niff"
cmake -S "$src/tests/package" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror" >"$work/consumer.log" ||
    { cat "$work/consumer.log"; exit 1; }
cmake --build "$work/consumer" >>"$work/consumer.log" || { cat "$work/consumer.log"; exit 1; }
run find_package "$work/consumer/consumer" # CMake gives it the library's directory as RUNPATH
if [[ $kind == static && $png == yes ]]; then
    # Without libspng where the consumer looks, find_package(niff) says what is missing
    # instead of failing at link time (or linking the build machine's file).
    # (find_library looks only under an empty root; find_package still finds niff)
    mkdir "$work/empty"
    if cmake -S "$src/tests/package" -B "$work/consumer_nospng" -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_FIND_ROOT_PATH="$work/empty" -DCMAKE_FIND_ROOT_PATH_MODE_LIBRARY=ONLY \
        >"$work/consumer_nospng.log" 2>&1; then
        fail "find_package(niff) succeeded where find_library finds no libspng"
    fi
    [[ $(tr -s ' \n' '  ' <"$work/consumer_nospng.log") == *"it needs libspng, which was not found"* ]] ||
        { cat "$work/consumer_nospng.log"; fail "find_package(niff) without libspng: no clear message"; }
    echo "   find_package without libspng: fails, naming libspng"
fi

step "the installed niff"
"$prefix/bin/niff" info "$arm" >/dev/null || fail "installed niff does not run"
# niff import runs niff-import from LIBEXECDIR/niff (where the tree has the Assimp front end);
# niff itself never needs libassimp.
helper=$(find "$prefix" -name niff-import -type f)
model=/usr/share/assimp/models/X/anim_test.x
import_ok() { "$1/bin/niff" import "$model" -o "$work/imported.niff" 2>/dev/null &&
    "$1/bin/niff" check "$work/imported.niff" >/dev/null 2>&1; }
if [[ -n $helper ]]; then
    [[ $helper == "$prefix/"*"/niff/niff-import" ]] || fail "niff-import installed as $helper"
    if readelf -d "$prefix/bin/niff" | grep -q 'libassimp'; then fail "bin/niff needs libassimp"; fi
    if [[ -r $model ]]; then
        import_ok "$prefix" || fail "the installed niff import does not run niff-import"
        echo "   niff import runs ${helper#"$prefix/"}"
    fi
fi
if [[ $kind == shared ]]; then
    exported=$(nm -D --defined-only "$libdir/libniff.so" | awk '{print $3}')
    others=$(grep -v '^niff_' <<<"$exported" || true)
    [[ -z $others ]] || fail "libniff.so exports more than niff_*: $(echo $others)"
    grep -qx niff_read_file <<<"$exported" || fail "libniff.so does not export niff_read_file"
    echo "   libniff.so exports $(wc -l <<<"$exported") symbols, all niff_*"
    runpath=$(readelf -d "$prefix/bin/niff" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p')
    [[ $runpath == "\$ORIGIN/../${libdir#"$prefix/"}" ]] || fail "niff's RUNPATH is '$runpath'"
    mv "$prefix" "$work/moved"
    "$work/moved/bin/niff" info "$arm" >/dev/null || fail "niff does not run from a moved prefix"
    if [[ -n $helper && -r $model ]]; then
        import_ok "$work/moved" || fail "niff import does not run from a moved prefix"
    fi
    mv "$work/moved" "$prefix"
    echo "   bin/niff: RUNPATH $runpath, runs from a moved prefix"
else
    if readelf -d "$prefix/bin/niff" | grep -q 'libniff'; then fail "niff needs a libniff.so"; fi
fi
echo "package test ($kind): passed"

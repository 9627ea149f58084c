#!/usr/bin/env bash
# The installed package, tested as its users use it: installs niff with a static
# (KIND=static) or shared (KIND=shared) libniff into a temporary prefix, then
# builds tests/package/consumer.c against the installed files only, with
# pkg-config and with CMake's find_package(niff), and runs it. Also checks what
# the install holds: only the public niff_* symbols exported by a shared
# libniff, an installed `niff` that finds its library through RUNPATH ($ORIGIN)
# even after the prefix is moved, and pkg-config flags that link a static
# libniff without --static.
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
    [[ $out == "ok libniff "* ]] || fail "$name: printed '$out'"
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
    $(pkg-config --cflags --libs niff) -o "$work/consumer_pc"
if [[ $kind == shared ]]; then
    run pkg-config "$work/consumer_pc" LD_LIBRARY_PATH="$libdir"
else
    run pkg-config "$work/consumer_pc"
    # shellcheck disable=SC2046
    cc -std=c11 -static-libgcc "$src/tests/package/consumer.c" \
        $(pkg-config --static --cflags --libs niff) -o "$work/consumer_pc_static"
    run "pkg-config --static" "$work/consumer_pc_static"
fi

step "CMake: find_package(niff) and niff::niff"
cmake -S "$src/tests/package" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror" >"$work/consumer.log" ||
    { cat "$work/consumer.log"; exit 1; }
cmake --build "$work/consumer" >>"$work/consumer.log" || { cat "$work/consumer.log"; exit 1; }
run find_package "$work/consumer/consumer" # CMake gives it the library's directory as RUNPATH

step "the installed niff"
"$prefix/bin/niff" info "$arm" >/dev/null || fail "installed niff does not run"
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
    mv "$work/moved" "$prefix"
    echo "   bin/niff: RUNPATH $runpath, runs from a moved prefix"
else
    if readelf -d "$prefix/bin/niff" | grep -q 'libniff'; then fail "niff needs a libniff.so"; fi
fi
echo "package test ($kind): passed"

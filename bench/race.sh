#!/usr/bin/env bash
# race.sh: issue 22's races in one command, from the project root:
#   bash bench/race.sh [ROUNDS [SECONDS]]        (default 3 rounds, 1 s a measurement)
# 1. the whole frame against ozz-animation 0.16.0 (bench/race/frame.cc): kirikobu and env_animal
#    from ../shared/real with their own envelopes, and the BVH mocap 01_01 imported at its own rate
#    (niff import --fps source) with a synthetic 100,000-vertex skin at k = 1, 2, 4;
# 2. the kernels against memcpy of the same bytes and against the core's peak (bench_skin --race);
# each in the default Release build and with -march=native (ozz gets the same flags), pinned to
# one core, ROUNDS rounds; then the tables of docs/bench.md (medians over the rounds, the load
# average at the start of each round). Everything is built under ${NIFF_RACE_DIR:-/tmp/niff-race22},
# never inside the repository; ozz comes from ${NIFF_OZZ_TARBALL:-../shared/bench/...tar.gz}.
set -euo pipefail
repo=$(pwd)
[ -f "$repo/CMakeLists.txt" ] && [ -f "$repo/bench/race/frame.cc" ] ||
  { echo "race.sh: run it from the niff repository root" >&2; exit 2; }
rounds=${1:-3}
secs=${2:-1}
shared=${NIFF_SHARED_DIR:-$repo/../shared}
tarball=${NIFF_OZZ_TARBALL:-$shared/bench/ozz-animation-0.16.0.tar.gz}
bvh=${NIFF_RACE_BVH:-/usr/share/assimp/models/BVH/01_01.bvh}
W=${NIFF_RACE_DIR:-/tmp/niff-race22}
mkdir -p "$W"
[ -d "$W/ozz-animation-0.16.0" ] || tar -xzf "$tarball" -C "$W"
pin="taskset -c 1"
$pin true 2>/dev/null || pin=""

for flavor in default native; do
  flags=""
  [ "$flavor" = native ] && flags="-march=native"
  o="$W/ozz-$flavor"
  if [ ! -f "$o/src/animation/offline/libozz_animation_offline.a" ]; then
    cmake -S "$W/ozz-animation-0.16.0" -B "$o" -DCMAKE_BUILD_TYPE=Release -Dozz_build_samples=OFF \
      -Dozz_build_howtos=OFF -Dozz_build_tests=OFF -Dozz_build_tools=OFF -Dozz_build_fbx=OFF \
      -Dozz_build_gltf=OFF -Dozz_build_postfix=OFF -DCMAKE_CXX_FLAGS="$flags" >/dev/null
    cmake --build "$o" -j2 --target ozz_geometry ozz_base ozz_animation ozz_animation_offline >/dev/null
  fi
  n="$W/niff-$flavor"
  cmake -S "$repo" -B "$n" -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="$flags" >/dev/null
  cmake --build "$n" -j2 --target niff_cli bench_skin >/dev/null 2>&1 || cmake --build "$n" -j2 >/dev/null
  g++ -O3 -DNDEBUG -std=c++17 $flags -I "$W/ozz-animation-0.16.0/include" -I "$repo/include" \
    "$repo/bench/race/frame.cc" "$n/libniff.a" "$o/src/animation/offline/libozz_animation_offline.a" \
    "$o/src/animation/runtime/libozz_animation.a" "$o/src/geometry/runtime/libozz_geometry.a" \
    "$o/src/base/libozz_base.a" -lm -o "$W/frame-$flavor"
done
[ -f "$W/0101.niff" ] || "$W/niff-default/niff" import --fps source "$bvh" -o "$W/0101.niff" >/dev/null 2>&1

log="$W/race.log"
: >"$log"
for round in $(seq 1 "$rounds"); do
  for flavor in default native; do
    load=$(cut -d' ' -f1 /proc/loadavg)
    echo "== round $round $flavor load $load" | tee -a "$log"
    for rig in kirikobu env_animal; do
      $pin "$W/frame-$flavor" "$shared/real/$rig.niff" "$secs" | tee -a "$log"
    done
    for k in 1 2 4; do
      $pin "$W/frame-$flavor" "$W/0101.niff" --skin 100000 "$k" "$secs" | tee -a "$log"
    done
    $pin "$W/niff-$flavor/bench_skin" --race "$secs" | grep '^| [124] ' | sed "s/^/kernel /" | tee -a "$log"
  done
done
python3 - "$log" <<'EOF'
import re, statistics, sys
rows, kern, loads = {}, {}, {}
flavor = None
for line in open(sys.argv[1]):
    m = re.match(r'== round (\d+) (\w+) load ([\d.]+)', line)
    if m:
        flavor = m.group(2)
        loads.setdefault(flavor, []).append(m.group(3))
        continue
    if line.startswith('rig='):
        f = dict(re.findall(r'(\w+(?:/\w+)?)=(\S+)', line))
        rig = line.split()[0][4:] + (' ' + line.split()[1] if line.split()[1].startswith('skin') else '')
        rows.setdefault((rig, flavor), []).append(f)
    if line.startswith('kernel |'):
        c = [x.strip() for x in line.split('|')[1:-1]]
        kern.setdefault((c[0], flavor), []).append(c)
med = lambda xs: statistics.median(float(x) for x in xs)
print('\n### Whole frame (us per frame, medians of %d rounds)\n' % max(len(v) for v in rows.values()))
print('| rig | build | ozz sample | hier | skin | **frame** | niff set_time | update | evaluate | **frame** | **niff/ozz** (range) | world diff | ozz sampled | half frame |')
print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
for (rig, fl), fs in rows.items():
    r = [float(f['niff/ozz']) for f in fs]
    cols = ['ozz_sample', 'ozz_hier', 'ozz_skin', 'ozz_frame', 'niff_set_time', 'niff_update', 'niff_evaluate', 'niff_frame']
    v = ['%.3f' % med(f[c] for f in fs) for c in cols]
    v[3], v[7] = '**%s**' % v[3], '**%s**' % v[7]
    print('| %s | %s | %s | **%.2f** (%.2f-%.2f) | %s | %s | %s |' % (
        rig, fl, ' | '.join(v), statistics.median(r), min(r), max(r),
        '%.1e' % max(float(f['world_diff']) for f in fs), '%.1e' % max(float(f['ozz_sampled']) for f in fs), '%.1e' % max(float(f['half_frame']) for f in fs)))
print('\n### Kernels against memcpy of the same bytes and the core\'s peak (medians of %d rounds)\n' % max(len(v) for v in kern.values()))
print('| k | build | B/v | niff Mvert/s | memcpy Mvert/s | **niff/memcpy** (range) | ops/vertex | peak Gops/s | bound Mvert/s | **niff/bound** |')
print('|---|---|---|---|---|---|---|---|---|---|')
for (k, fl), cs in kern.items():
    r = [float(c[5]) for c in cs]
    print('| %s | %s | %s | %.0f | %.0f | **%.2f** (%.2f-%.2f) | %s | %.0f | %.0f | **%.2f** |' % (
        k, fl, cs[0][1], med(c[3] for c in cs), med(c[4] for c in cs), statistics.median(r), min(r), max(r),
        cs[0][6], med(c[7] for c in cs), med(c[8] for c in cs), med(c[9] for c in cs)))
print('\nload average at the start of each round: ' + '; '.join('%s %s' % (fl, ', '.join(l)) for fl, l in loads.items()))
EOF

#!/usr/bin/env bash
# The rooms of src/ are layers, and a room may use only the rooms below it, never one beside
# or above it (style.md: the writer does not call the checker; a thin layer above both does):
#
#   util < format < rules < check, build, eval < convert, import, edit < api, nvf, render
#
# Checked twice: every #include of a room's private header or of a public header that belongs
# to one room (niff/check.h is the checker's, niff/eval.h the evaluator's, ...), and, given an
# nm and the library's object files, every symbol an object takes from another room's object.
#
#   bash tests/layers.sh SRC_DIR [NM OBJECT...]
#
# (the objects may also come as one ;-separated list, as CMake's $<TARGET_OBJECTS> gives them)
set -euo pipefail

src=${1:?usage: $0 SRC_DIR [NM OBJECT...]}
shift
declare -A rank=([util]=0 [format]=1 [rules]=2 [check]=3 [build]=3 [eval]=3 [convert]=4
    [import]=4 [edit]=4 [api]=5 [nvf]=5 [render]=5)
# public headers that declare one room's calls (niff.h, model.h, codes.h are everyone's)
declare -A public=([check.h]=check [build.h]=build [eval.h]=eval [view.h]=convert
    [gltf.h]=convert [wavefront.h]=convert [import.h]=import [n64.h]=import [visit.h]=format
    [nvf.h]=nvf [render.h]=render [json.h]=api
    [upgrade.h]=edit [optimize.h]=edit)
bad=0
complain() {
    echo "layers: $*" >&2
    bad=1
}

for dir in "$src"/src/*/; do
    room=$(basename "$dir")
    [[ -n ${rank[$room]:-} ]] || complain "src/$room/ is a room without a layer (add it to tests/layers.sh)"
done

# the library reads no environment variable (issue 23): the tool and the tests pass settings in
while IFS= read -r hit; do
    complain "${hit#"$src"/}: the library reads no environment variable (take it as an option)"
done < <(grep -rnE '\b(secure_)?getenv\s*\(|\benviron\b' "$src/src" --include='*.c' --include='*.h' || true)

# includes
while IFS=: read -r file line text; do
    room=${file#"$src"/src/}
    room=${room%%/*}
    inc=$(sed -n 's/^#include "\([^"]*\)".*/\1/p' <<<"$text")
    used=${inc%%/*}
    [[ $used == "$inc" ]] && continue # beside the file, in its own room
    if [[ $used == niff ]]; then
        used=${public[${inc#niff/}]:-}
        [[ -z $used ]] && continue
    fi
    [[ $used == "$room" ]] && continue
    if [[ -z ${rank[$used]:-} || -z ${rank[$room]:-} ]] || ((rank[$used] >= rank[$room])); then
        complain "${file#"$src"/}:$line includes $inc: $room may not use $used"
    fi
done < <(grep -rn '^#include "' "$src/src" --include='*.c' --include='*.h')

# symbols
if (($# > 1)); then
    nm=$1
    shift
    objects=()
    for arg in "$@"; do
        IFS=';' read -r -a part <<<"$arg"
        objects+=("${part[@]}")
    done
    # nm -A: "OBJECT: [VALUE] TYPE SYMBOL" per line; an object's room is its directory's name
    ranks=$(for r in "${!rank[@]}"; do echo "$r=${rank[$r]}"; done)
    result=$("$nm" -A -g "${objects[@]}" | awk -v ranks="$ranks" '
        BEGIN { n = split(ranks, kv, "\n"); for (i = 1; i <= n; i++) { split(kv[i], p, "="); rank[p[1]] = p[2] } }
        {
            obj = $1; sub(/:$/, "", obj); k = split(obj, part, "/"); room = part[k - 1]
            sym = $NF; type = $(NF - 1)
            if (type == "U") { nuse++; use_obj[nuse] = obj; use_room[nuse] = room; use_sym[nuse] = sym }
            else def[sym] = room
        }
        END {
            checked = 0
            for (i = 1; i <= nuse; i++) {
                d = def[use_sym[i]]; r = use_room[i]
                if (d == "" || d == r) continue
                checked++
                if (!(d in rank) || !(r in rank) || rank[d] + 0 >= rank[r] + 0) {
                    o = use_obj[i]; sub(/.*\/src\//, "", o)
                    print "bad " o " uses " use_sym[i] " of " d ": " r " may not use " d
                }
            }
            print "checked " checked
        }')
    checked=$(sed -n 's/^checked //p' <<<"$result")
    while read -r line; do complain "$line"; done < <(sed -n 's/^bad //p' <<<"$result")
    ((checked > 0)) || complain "no symbol crosses a room: are these the library's objects? (${objects[*]:0:3} ...)"
    echo "layers: ${#objects[@]} objects, $checked uses of another room's symbols"
fi
((bad == 0)) && echo "layers: every include and symbol use between rooms points down"
exit $bad

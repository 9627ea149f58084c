/* The N64 target's diagnostic codes (08xx), part of NIFF_CODES (niff/codes.h):
 * what niff2nvf and the console refuse or handle badly, reported by
 * niff_check with NIFF_TARGET_N64 (`niff check --target n64`). Errors where
 * niff2nvf stops, warnings otherwise; docs/codes.md and docs/n64.md. */
#ifndef NIFF_N64_CODES_H
#define NIFF_N64_CODES_H

#define NIFF_N64_CODES(X)                                                                       \
    X(N64_S16_RANGE, 801, WARNING, "positions beyond the s16 range at the N64 scale")           \
    X(N64_MERGE, 802, WARNING, "distinct vertices fall on one point at 1/scale")                \
    X(N64_TMEM, 803, WARNING, "texture texels larger than TMEM")                                \
    X(N64_TEX_POW2, 804, WARNING, "wrapped or mirrored texture size not a power of two")        \
    X(N64_YUV, 805, ERROR, "YUV texture (niff2nvf stops)")                                      \
    X(N64_PALETTE_COLORS, 806, WARNING, "texture has more colours than its palette's entries")  \
    X(N64_EXTERNAL, 807, WARNING, "external references, which niff2nvf does not resolve")       \
    X(N64_DARK_LIGHT, 808, WARNING, "Light of zero ambient and no directional light (dropped)") \
    X(N64_RDRAM, 809, WARNING, "Vtx, display list and texture bytes past the RDRAM budget")

#endif

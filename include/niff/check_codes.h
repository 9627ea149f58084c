/* Codes of the checker's rules; see niff/codes.h for the format and
 * docs/codes.md for what each one means and where it comes from.
 *
 * 03xx structure, 04xx references (0401-0431: one code per target, so the
 * number says which list the bad index points into), 05xx Envelope System
 * semantics, 06xx other semantic rules. An ERROR is a rule the spec states
 * whose breaking leaves a file that niff2nvf and the N64 could not use (an
 * index out of range, a cycle, misaligned groups). Everything else is a
 * WARNING: a written rule real files break (the R number of docs/format.md
 * §9 is in the summary), a rule the spec only implies, one whose breaking
 * harms no reader, or something legal but suspicious (docs/codes.md). */
#ifndef NIFF_CHECK_CODES_H
#define NIFF_CHECK_CODES_H

#define NIFF_CHECK_CODES(X)                                                                        \
    X(WRITE_REFUSED, 300, ERROR, "the writer refuses a model that fails the checks")               \
    /* 03xx structure */                                                                           \
    X(HEADER_SIZE, 301, WARNING, "*_header_size differs from the size the data needs")             \
    X(LIST_NUM_BYTE, 302, ERROR, "FileHeader *_list_num_byte differs from the list's size")        \
    X(SIZE_FIELD, 303, ERROR, "size field differs from what the data needs")                       \
    X(THIS_INDEX, 304, ERROR, "this_*_index differs from the element's position")                  \
    X(LIST_MISSING, 305, WARNING, "a list the file's NIFF version has is missing")                 \
    X(LIST_ABSENT, 306, WARNING, "NIFF 2.0 file without ClusterList/ExternalNameList (R3)")        \
    X(LIST_ORDER, 307, WARNING, "list out of the order of spec section 2.1 (R2)")                  \
    /* 04xx references: index out of range, by target */                                           \
    X(REF_NAME, 401, ERROR, "index out of range of NameList")                                      \
    X(REF_EXTERNAL_NAME, 402, ERROR, "index out of range of ExternalNameList")                     \
    X(REF_VTX_GROUP, 403, ERROR, "index out of range of VtxList (VtxGroup)")                       \
    X(REF_VTX_NV_GROUP, 404, ERROR, "index out of range of VectorList (VtxNvGroup)")               \
    X(REF_TRI_NV_GROUP, 405, ERROR, "index out of range of VectorList (TriNvGroup)")               \
    X(REF_VTX_COLOR_GROUP, 406, ERROR, "index out of range of ColorList (VtxColorGroup)")          \
    X(REF_TRI_COLOR_GROUP, 407, ERROR, "index out of range of ColorList (TriColorGroup)")          \
    X(REF_ST_GROUP, 408, ERROR, "index out of range of StList (StGroup)")                          \
    X(REF_OBJ, 409, ERROR, "index out of range of ObjList")                                        \
    X(REF_CHAIN_ROOT, 410, ERROR, "index out of range of ChainRootList")                           \
    X(REF_JOINT, 411, ERROR, "index out of range of JointList")                                    \
    X(REF_WEIGHT_GROUP, 412, ERROR, "index out of range of WeightList")                            \
    X(REF_EFFECTOR, 413, ERROR, "index out of range of EffectorList")                              \
    X(REF_SHAPE, 414, ERROR, "index out of range of ShapeList")                                    \
    X(REF_PART, 415, ERROR, "index out of range of PartList")                                      \
    X(REF_MAT, 416, ERROR, "index out of range of MatList")                                        \
    X(REF_TEX, 417, ERROR, "index out of range of TexList")                                        \
    X(REF_TEX_IMG, 418, ERROR, "index out of range of TexImgList")                                 \
    X(REF_ANIM_GROUP, 419, ERROR, "index out of range of AnimList")                                \
    X(REF_TRI_GROUP, 420, ERROR, "index out of range of TriList")                                  \
    X(REF_ENVELOPE, 421, ERROR, "index out of range of EnvelopeList")                              \
    X(REF_CLUSTER_SHAPE, 422, ERROR, "index out of range of ClusterList")                          \
    X(REF_ENV, 423, ERROR, "index out of range of EnvList")                                        \
    X(REF_CAM, 424, ERROR, "index out of range of CamList")                                        \
    X(REF_LIGHT, 425, ERROR, "index out of range of LightList")                                    \
    X(REF_COLL_GROUP, 426, ERROR, "index out of range of CollList")                                \
    X(REF_SWITCH, 427, ERROR, "index out of range of SwitchList")                                  \
    X(REF_COLOR_PALETTE, 428, ERROR, "index out of range of ColorPaletteList")                     \
    X(REF_GEOMETRY_TRI, 429, ERROR, "Part tri_index out of range of its Shape's geometry")         \
    X(REF_ENVELOPE_PART, 430, ERROR, "envelope part index out of range of the parts of that kind") \
    X(REF_CLUSTER, 431, ERROR, "cluster index out of range of its ClusterShape")                   \
    /* 044x other reference rules */                                                               \
    X(INDEX_IN_GROUP, 440, ERROR, "per-triangle or per-vertex index outside its group")            \
    X(KIND, 441, ERROR, "kind_of_* is not one of the tags allowed for the field")                  \
    X(NONE_NOT_ALLOWED, 442, ERROR, "0xffffffff where the spec allows no \"none\"")                \
    X(EXTERNAL, 443, ERROR, "external reference incomplete or inconsistent")                       \
    X(OBJ_CYCLE, 444, ERROR, "Obj hierarchy (obj_child_link, obj_lod_link) has a cycle")           \
    X(OBJ_PARENT, 445, WARNING, "obj_parent_link disagrees with the Obj that links it (R13)")      \
    X(OBJ_PARENT_NONE, 446, WARNING, "obj_parent_link 0xffffffff for a linked child (R13)")        \
    X(OBJ_MULTI_PARENT, 447, ERROR, "Obj linked as a child by more than one Obj")                  \
    X(PART_TRI_GROUP, 448, WARNING,                                                                \
      "Part tri_group_index differs from its Shape's shape_tri_link")                              \
    X(PART_TRI_GROUP_NONE, 449, WARNING, "Part tri_group_index 0xffffffff (R12)")                  \
    X(PART_SHAPES, 450, WARNING, "Part linked by Shapes with different geometry")                  \
    X(INDEX_NO_GROUP, 451, WARNING, "index given where the group index is 0xffffffff (no data)")   \
    X(EXTERNAL_IGNORED, 452, WARNING, "external indices beside an internal reference")             \
    X(COLOR_INDEX_UNUSED, 453, WARNING,                                                            \
      "colour index outside its group where no Mat of the triangles reads that colour")            \
    X(LOCAL_LIGHT_UNUSED, 454, WARNING,                                                            \
      "Mat local_light_index names no Light, and no local light is read")                          \
    X(TEX_IMG_UNUSED, 455, WARNING, "Tex no Mat names has no TexImg")                              \
    X(ST_INDEX_UNUSED, 456, WARNING,                                                               \
      "texture coordinate index outside its group where no Mat of the triangles is textured")      \
    /* 05xx Envelope System */                                                                     \
    X(ENVELOPE_TYPE, 501, WARNING, "envelope_type is not 0")                                       \
    X(TABLE_NUM, 502, ERROR, "MorphPart table_num is not 9, 17, 33 or 65")                         \
    X(WP_VTX_ALIGN, 503, ERROR, "WeightedPart per-node VtxGroup/WeightGroup lengths differ")       \
    X(WP_VTX_NV_ALIGN, 504, ERROR, "WeightedPart per-node VtxNvGroup lengths differ")              \
    X(WP_TRI_ALIGN, 505, ERROR, "WeightedPart per-node TriNvGroup/TriColorGroup lengths differ")   \
    X(WP_VTX_COLOR_ALIGN, 506, ERROR, "WeightedPart per-node VtxColorGroup lengths differ")        \
    X(WP_VTX_COLOR_ONE, 507, WARNING,                                                              \
      "WeightedPart fills only some per-node VtxColorGroups (R11)")                                \
    X(MORPH_ALIGN, 508, ERROR, "MorphPart table entries are not index-aligned")                    \
    X(ENV_VTX_INDEX, 509, ERROR, "EnvelopeVtx index outside the groups of the part it names")      \
    X(ENV_TRI_INDEX, 510, ERROR, "EnvelopeTri index outside the groups of its owner part")         \
    X(WEIGHT_INDEX, 511, ERROR, "weight_index wrong for the vertex's part")                        \
    X(WEIGHT_INDEX_TRI, 512, ERROR, "weight_index_tri wrong for the triangle's vertices")          \
    X(WEIGHT_RANGE, 513, WARNING, "weight outside 0..100 %")                                       \
    X(WEIGHT_SUM, 514, WARNING, "a vertex's weights do not sum to 100 % (R9)")                     \
    X(VTX_NV_INDEX, 515, WARNING, "vtx_nv_index differs from vtx_index (R10)")                     \
    X(UNREFERENCED_GROUP, 516, WARNING, "group referenced by nothing")                             \
    X(UNREFERENCED_NODE, 517, WARNING, "geometry node or envelope part referenced by nothing")     \
    X(WEIGHT_INDEX_UNUSED, 518, WARNING, "weight_index(_tri) where no WeightedPart uses it")       \
    X(WEIGHT_NOT_FINITE, 519, ERROR, "weight is NaN or infinite")                                  \
    /* 06xx other semantics */                                                                     \
    X(NAME_CHARS, 601, WARNING, "name has characters outside 0x21-0x7e")                           \
    X(OBJ_CHILD_NUM, 602, ERROR, "obj_child_num larger than 32")                                   \
    X(SHAPE_TYPE, 603, WARNING, "shape_type has both SHAPE_TYPE_AA and SHAPE_TYPE_RA (R28)")       \
    X(MAT_TEX_NUM, 604, ERROR, "Mat tex_num larger than 2")                                        \
    X(JOINT_LINK, 605, ERROR, "Joint must link exactly one of the next Joint and the Effector")    \
    X(ANIM_CONSTRAINT, 606, WARNING,                                                               \
      "constraint node set without its channel bit, or the reverse")                               \
    X(KEY_FRAME_FAR, 607, WARNING, "key frame far beyond the AnimGroup's other keys")

#endif

/* Which Mat draws a triangle, and what a MAT_TYPE_NIFF combiner word takes
 * its colour from (§2-2, §3.10, §3.11): the checker asks which per-corner
 * data a geometry's Mats read, the scene gathering builds its materials;
 * both from these two rules. */
#include "rules/rules.h"

uint32_t niffi_mat_of(uint32_t part_mat, uint32_t shape_mat, uint32_t obj_mat)
{
    if (part_mat != NIFF_USE_SHAPE_MAT && part_mat != NIFF_NONE) return part_mat;
    if (shape_mat != NIFF_NONE) return shape_mat;
    return obj_mat;
}

unsigned niffi_cc_niff_inputs(uint32_t word, int alpha)
{
    if (word == NIFF_NONE) return 0;
    /* the alpha bits are the colour bits 16 places up (NIFF_MAT_CC_NIFF_*) */
    return (unsigned)((alpha ? word >> 16 : word) & NIFFI_CC_ALL);
}

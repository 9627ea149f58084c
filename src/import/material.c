/* Materials and textures (docs/import.md, "Materials"): one Mat per
 * material of the description, prim and diffuse colour = its diffuse
 * colour and opacity; an image becomes one TexImg (RGBA8888, row 0 at the
 * bottom, R17) and each material showing it a Tex of the whole image. The
 * image is not resized: fitting it to the N64's texture memory is the
 * converter's job. */
#include <stdlib.h>

#include "import/internal.h"
#include "util/alloc.h"

/* The Tex format the converter is asked for: 16-bit RGBA, the N64's usual
 * full-colour format (the TexImg itself is always RGBA8888). */
#define IMPORT_TEX_TYPE (NIFF_TEX_FORM_RGBA | NIFF_TEX_DEPTH_16)

static float clamp01(float v)
{
    return v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v;
}

static niff_color color_of(const float c[4])
{
    niff_color k = {clamp01(c[0]), clamp01(c[1]), clamp01(c[2]), clamp01(c[3])};
    return k;
}

static uint32_t wrap_word(uint32_t wrap, uint32_t clamp, uint32_t mirror)
{
    return wrap == 1 ? clamp : wrap == 2 ? mirror : NIFF_TEX_WRAP;
}

static int add_texture(niffi_import *im, uint32_t material, uint32_t mat)
{
    const niff_import_material *m = &im->scene->material[material];
    const niff_import_image *g = &im->scene->image[m->image];
    if (im->tex_of[m->image] == NIFF_NONE) {
        im->tex_of[m->image] = niff_add_tex_img(im->f, g->rgba, g->width, g->height, im->err);
        if (im->tex_of[m->image] == NIFF_NONE) return 0;
    }
    uint32_t name = niffi_import_name(im, g->name, "image", m->image);
    if (name == NIFF_NONE) return 0;
    uint32_t tex =
        niff_add_tex(im->f, name, im->tex_of[m->image], g->width, g->height, IMPORT_TEX_TYPE,
                     wrap_word(m->wrap_s, NIFF_TEX_CLAMP_S, NIFF_TEX_MIRROR_S),
                     wrap_word(m->wrap_t, NIFF_TEX_CLAMP_T, NIFF_TEX_MIRROR_T), im->err);
    return tex != NIFF_NONE && niff_add_mat_tex(im->f, mat, tex, im->err) != NIFF_NONE;
}

int niffi_import_materials(niffi_import *im)
{
    const niff_import_scene *s = im->scene;
    im->mat_of = niffi_malloc(&im->opts.allocator,
                              (s->material_num ? s->material_num : 1) * sizeof *im->mat_of);
    im->tex_of =
        niffi_malloc(&im->opts.allocator, (s->image_num ? s->image_num : 1) * sizeof *im->tex_of);
    if (!im->mat_of || !im->tex_of)
        return niffi_import_fail(im, NIFF_E_OUT_OF_MEMORY, "out of memory", "%s", "import");
    for (uint32_t i = 0; i < s->image_num; i++) im->tex_of[i] = NIFF_NONE;
    for (uint32_t i = 0; i < s->material_num; i++) {
        const niff_import_material *m = &s->material[i];
        niff_color diffuse = color_of(m->diffuse), ambient = color_of(m->ambient),
                   emission = color_of(m->emission);
        uint32_t name = niffi_import_name(im, m->name, "material", i);
        if (name == NIFF_NONE) return 0;
        uint32_t mat = niff_add_mat(im->f, name, &diffuse, im->err);
        if (mat == NIFF_NONE) return 0;
        niff_mat *x = &im->f->mat_list.mat[mat];
        x->ambient_red = ambient.red_component;
        x->ambient_green = ambient.green_component;
        x->ambient_blue = ambient.blue_component;
        x->ambient_alpha = ambient.alpha_component;
        x->emission_red = emission.red_component;
        x->emission_green = emission.green_component;
        x->emission_blue = emission.blue_component;
        x->emission_alpha = emission.alpha_component;
        im->mat_of[i] = mat;
        if (m->image != NIFF_NONE && !add_texture(im, i, mat)) return 0;
    }
    return 1;
}

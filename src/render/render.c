/* niff_render_scene (include/niff/render.h): gathers the scene, poses it,
 * finds the camera, shades every triangle corner (the material's colour,
 * Lambert lighting, or one of the diagnostic colourings) and hands the
 * triangles to the rasterizer: opaque and cut-out ones first, then the
 * blended ones in the file's order without writing depth. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "render/render_internal.h"
#include "util/alloc.h"
#include "util/error.h"
#include "util/vec3.h"

#define RA(r) (&(r)->allocator_)

/* The light where the file has no DirLight: ambient, and one white light
 * from above the camera's left shoulder (in the camera's axes). */
#define DEFAULT_AMBIENT 0.35f
#define DEFAULT_DIFFUSE 0.75f
static const float default_dir_cam[3] = {-0.35f, 0.6f, 0.72f};

/* --shading parts: FullWeightedPart, WeightedPart, MorphPart, and the rest
 * (TriGroups, Clusters). */
static const float part_color[4][3] = {
    {0.20f, 0.45f, 0.95f}, {1.00f, 0.55f, 0.10f}, {0.80f, 0.20f, 0.85f}, {0.60f, 0.60f, 0.60f}};

void niffi_render_note(niff_render *r, const char *fmt, ...)
{
    va_list ap;
    r->note_count++;
    if (r->note_num >= NIFF_RENDER_NOTE_MAX) return;
    va_start(ap, fmt);
    vsnprintf(r->note[r->note_num].message, sizeof r->note[0].message, fmt, ap);
    va_end(ap);
    r->note_num++;
}

void niff_render_free(niff_render *r)
{
    if (!r) return;
    niff_allocator a = r->allocator_;
    niffi_free(&a, r->rgba);
    niffi_free(&a, r);
}

/* ------------------------------------------------------------ lighting */

typedef struct render_ctx {
    niff_render *r;
    const niff_file *f;
    const niff_view *scene;
    const niffi_camera *cam;
    const niff_render_opts *o;
    int default_light; /* the file has no DirLight */
    float default_dir[3];
    float view_proj[16];
} render_ctx;

/* Lambert: the ambient plus each DirLight's colour times max(0, n . l),
 * over Lights [first, first + count); positional lights shine from their
 * position without attenuation. */
static void light_file(const render_ctx *c, uint32_t first, uint32_t count, const float n[3],
                       const float p[3], float out[3])
{
    out[0] = out[1] = out[2] = 0;
    for (uint32_t i = first; i < first + count && i < c->f->light_list.light_num; i++) {
        const niff_light *l = &c->f->light_list.light[i];
        out[0] += l->ambient_r;
        out[1] += l->ambient_g;
        out[2] += l->ambient_b;
        for (uint32_t k = 0; k < l->dir_light_num; k++) {
            const niff_dir_light *d = &l->dir_light[k];
            float dir[3] = {d->dir_x, d->dir_y, d->dir_z};
            if (d->dir_light_tag == NIFF_TAG_DIR_LIGHT_POSITION) {
                dir[0] = d->pos_x - p[0];
                dir[1] = d->pos_y - p[1];
                dir[2] = d->pos_z - p[2];
            }
            if (!niffi_unit3f(dir, 0.0f)) continue;
            float s = niffi_dot3f(n, dir);
            if (!(s > 0)) continue;
            out[0] += s * d->dir_color_r;
            out[1] += s * d->dir_color_g;
            out[2] += s * d->dir_color_b;
        }
    }
}

static void light_default(const render_ctx *c, const float n[3], float out[3])
{
    float s = niffi_dot3f(n, c->default_dir);
    float v = DEFAULT_AMBIENT + (s > 0 ? s * DEFAULT_DIFFUSE : 0);
    out[0] = out[1] = out[2] = v;
}

/* The light on a corner of a triangle of material `sm`. */
static void light_of(const render_ctx *c, const niff_view_material *sm, const float n[3],
                     const float p[3], float out[3])
{
    const niff_file *f = c->f;
    if (c->default_light || c->o->shading != NIFF_RENDER_SHADING_MATERIAL) {
        light_default(c, n, out);
        return;
    }
    uint32_t first = 0, count = f->light_list.light_num;
    if (sm->mat != NIFF_NONE) {
        const niff_mat *mat = &f->mat_list.mat[sm->mat];
        if ((mat->mat_shade_type & 3u) == 1u && mat->local_light_index < count) {
            first = mat->local_light_index;
            count = 1;
        }
    }
    light_file(c, first, count, n, p, out);
}

/* ------------------------------------------------------------ corners */

static float clamp01(float v)
{
    return v > 0 ? (v < 1 ? v : 1) : 0;
}

/* 0 blue, 0.25 cyan, 0.5 green, 0.75 yellow, 1 red. */
static void ramp(float w, float out[3])
{
    w = clamp01(w);
    out[0] = clamp01(4 * w - 2);
    out[1] = w < 0.25f ? 4 * w : w > 0.75f ? 4 - 4 * w : 1;
    out[2] = clamp01(2 - 4 * w);
}

static float weight_of(const render_ctx *c, const niff_view_mesh *m, uint32_t v)
{
    const niff_view_part *part = &m->part[m->vtx_part[v]];
    uint32_t node = c->o->weight_node;
    if (part->kind == NIFF_TAG_WEIGHTED_PART && part->weight) {
        for (uint32_t j = 0; j < part->node_num; j++)
            if (part->node[j] == node)
                return part->weight[(size_t)j * part->vtx_num + m->vtx_index[v]];
        return 0;
    }
    return part->node_num > 0 && part->node[0] == node ? 1.0f : 0.0f;
}

static void corner_color(const render_ctx *c, const niff_view_mesh *m, const niff_view_material *sm,
                         uint32_t v, const float n[3], float out[4])
{
    const float *p = &m->posed_position[3 * (size_t)v];
    float light[3];
    switch (c->o->shading) {
    case NIFF_RENDER_SHADING_NORMALS:
        for (int k = 0; k < 3; k++) out[k] = n[k] * 0.5f + 0.5f;
        out[3] = 1;
        return;
    case NIFF_RENDER_SHADING_PARTS: {
        uint32_t kind = m->part[m->vtx_part[v]].kind;
        int slot = kind == NIFF_TAG_FULL_WEIGHTED_PART ? 0
                   : kind == NIFF_TAG_WEIGHTED_PART    ? 1
                   : kind == NIFF_TAG_MORPH_PART       ? 2
                                                       : 3;
        memcpy(out, part_color[slot], 3 * sizeof(float));
        break;
    }
    case NIFF_RENDER_SHADING_WEIGHTS: ramp(weight_of(c, m, v), out); break;
    default:
        for (int k = 0; k < 4; k++) out[k] = sm->base_color[k];
        if (sm->vertex_color && m->color)
            for (int k = 0; k < 4; k++) out[k] *= m->color[4 * (size_t)v + (size_t)k];
        if (!sm->lit) return;
    }
    out[3] = c->o->shading == NIFF_RENDER_SHADING_MATERIAL ? out[3] : 1.0f;
    light_of(c, sm, n, p, light);
    for (int k = 0; k < 3; k++) out[k] *= clamp01(light[k]);
}

static void transform(const float m[16], const float p[3], float out[4])
{
    for (int r = 0; r < 4; r++)
        out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
}

static void mat_mul(const float a[16], const float b[16], float out[16])
{
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += (double)a[4 * k + row] * b[4 * col + k];
            out[4 * col + row] = (float)s;
        }
}

/* Draws one triangle; 1 when it reached the picture. */
static int draw_tri(const render_ctx *c, niffi_target *t, const niff_view_mesh *m,
                    const niff_view_material *sm, const niffi_rstate *st, const uint32_t idx[3])
{
    const float *p[3];
    float e1[3], e2[3], face[3], to_eye[3];
    for (int k = 0; k < 3; k++) p[k] = &m->posed_position[3 * (size_t)idx[k]];
    for (int k = 0; k < 3; k++) {
        e1[k] = p[1][k] - p[0][k];
        e2[k] = p[2][k] - p[0][k];
    }
    face[0] = e1[1] * e2[2] - e1[2] * e2[1];
    face[1] = e1[2] * e2[0] - e1[0] * e2[2];
    face[2] = e1[0] * e2[1] - e1[1] * e2[0];
    if (c->cam->ortho)
        memcpy(to_eye, c->cam->z, sizeof to_eye);
    else
        for (int k = 0; k < 3; k++) to_eye[k] = c->cam->eye[k] - p[0][k];
    int front = niffi_dot3f(face, to_eye) > 0;
    if (!sm->double_sided && front == (sm->cull_front != 0)) return 0;
    int have_face = niffi_unit3f(face, 0.0f);
    niffi_rvertex v[3];
    for (int k = 0; k < 3; k++) {
        float n[3] = {0, 0, 0};
        if (m->posed_normal) memcpy(n, &m->posed_normal[3 * (size_t)idx[k]], sizeof n);
        if (!m->posed_normal || niffi_dot3f(n, n) == 0) {
            if (have_face) memcpy(n, face, sizeof n);
        }
        if (!front)
            for (int j = 0; j < 3; j++) n[j] = -n[j];
        transform(c->view_proj, p[k], v[k].clip);
        corner_color(c, m, sm, idx[k], n, v[k].vary);
        v[k].vary[4] = m->st ? m->st[2 * (size_t)idx[k]] : 0;
        v[k].vary[5] = m->st ? m->st[2 * (size_t)idx[k] + 1] : 0;
    }
    return niffi_raster_tri(t, v, st);
}

static void state_of(const render_ctx *c, const niff_view_material *sm, niffi_rstate *st)
{
    const niff_view *s = c->scene;
    memset(st, 0, sizeof *st);
    st->alpha_mode = sm->alpha_mode;
    if (c->o->shading != NIFF_RENDER_SHADING_MATERIAL) {
        st->alpha_mode = NIFF_VIEW_ALPHA_OPAQUE;
        return;
    }
    if (sm->texture == NIFF_NONE || sm->texture >= s->texture_num) return;
    const niff_view_texture *tx = &s->texture[sm->texture];
    if (tx->image == NIFF_NONE || tx->image >= s->image_num) return;
    st->image = &s->image[tx->image];
    st->wrap_s = tx->wrap_s;
    st->wrap_t = tx->wrap_t;
    st->filter = tx->filter;
}

static void draw(const render_ctx *c, niffi_target *t)
{
    const niff_view *s = c->scene;
    uint64_t skipped = 0;
    for (int pass = 0; pass < 2; pass++)
        for (uint32_t i = 0; i < s->mesh_num; i++) {
            const niff_view_mesh *m = &s->mesh[i];
            for (uint32_t q = 0; q < m->prim_num; q++) {
                const niff_view_primitive *pr = &m->prim[q];
                const niff_view_material *sm = &s->material[pr->material];
                niffi_rstate st;
                state_of(c, sm, &st);
                if ((st.alpha_mode == NIFF_VIEW_ALPHA_BLEND) != (pass == 1)) continue;
                for (uint32_t k = 0; k < pr->tri_num; k++) {
                    const uint32_t *idx = &pr->index[3 * (size_t)k];
                    int finite = 1;
                    for (int j = 0; j < 3; j++) {
                        const float *p = &m->posed_position[3 * (size_t)idx[j]];
                        finite &= isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
                    }
                    if (!finite) {
                        skipped++;
                        continue;
                    }
                    if (draw_tri(c, t, m, sm, &st, idx)) c->r->triangles_drawn++;
                }
            }
        }
    if (skipped)
        niffi_render_note(c->r,
                          "%llu triangle(s) with a corner not at a finite position: not drawn",
                          (unsigned long long)skipped);
}

static int scene_has_triangles(const niff_view *s)
{
    for (uint32_t i = 0; i < s->mesh_num; i++)
        for (uint32_t q = 0; q < s->mesh[i].prim_num; q++)
            if (s->mesh[i].prim[q].tri_num) return 1;
    return 0;
}

/* Clears the picture and draws the scene through `cam`. */
static void draw_with(render_ctx *c, niffi_target *t, const niffi_camera *cam)
{
    niff_render *r = c->r;
    size_t pixels = (size_t)t->width * t->height;
    c->cam = cam;
    for (int k = 0; k < 3; k++)
        c->default_dir[k] = default_dir_cam[0] * cam->x[k] + default_dir_cam[1] * cam->y[k] +
                            default_dir_cam[2] * cam->z[k];
    niffi_unit3f(c->default_dir, 0.0f);
    mat_mul(cam->projection, cam->view, c->view_proj);
    for (size_t i = 0; i < pixels; i++) {
        memcpy(&t->rgba[4 * i], c->o->background, 4);
        t->depth[i] = INFINITY;
        t->drawn[i] = 0;
    }
    r->triangles_drawn = r->pixels_drawn = 0;
    draw(c, t);
    for (size_t i = 0; i < pixels; i++) r->pixels_drawn += t->drawn[i];
}

/* ------------------------------------------------------------ the entry */

static niff_render *fail(niff_render *r, niff_view *v, niff_pose *pose, niffi_target *t)
{
    if (t && r) {
        niffi_free(RA(r), t->depth);
        niffi_free(RA(r), t->drawn);
    }
    niff_view_free(v);
    niff_pose_free(pose);
    niff_render_free(r);
    return NULL;
}

static int file_has_dir_light(const niff_file *f)
{
    for (uint32_t i = 0; i < f->light_list.light_num; i++)
        if (f->light_list.light[i].dir_light_num) return 1;
    return 0;
}

niff_render *niff_render_scene(const niff_file *f, const niff_render_opts *opts, niff_error *err)
{
    niff_render_opts o;
    niff_render *r = NULL;
    niff_view *scene = NULL;
    niff_pose *own_pose = NULL;
    niffi_target t;
    niffi_camera cam;
    render_ctx c;
    memset(&t, 0, sizeof t);
    niffi_error_clear(err);
    if (!f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "no file");
        return NULL;
    }
    memset(&o, 0, sizeof o);
    if (opts) o = *opts;
    if (!o.width) o.width = NIFF_RENDER_DEFAULT_WIDTH;
    if (!o.height) o.height = NIFF_RENDER_DEFAULT_HEIGHT;
    if (o.width > NIFF_RENDER_MAX_SIDE || o.height > NIFF_RENDER_MAX_SIDE) {
        niffi_error_set(err, NIFF_E_RENDER_OPTION, 0, 0, "",
                        "a picture of %ux%u: at most %u pixels a side", (unsigned)o.width,
                        (unsigned)o.height, (unsigned)NIFF_RENDER_MAX_SIDE);
        return NULL;
    }
    if (o.shading > NIFF_RENDER_SHADING_WEIGHTS || o.camera_mode > NIFF_RENDER_CAMERA_MATRICES) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "unknown shading or camera mode");
        return NULL;
    }
    if (o.shading == NIFF_RENDER_SHADING_WEIGHTS && o.weight_node >= niff_node_num(f)) {
        niffi_error_set(err, NIFF_E_RENDER_OPTION, 0, 0, "",
                        "weights of node %u asked for, but the file has %u nodes",
                        (unsigned)o.weight_node, (unsigned)niff_node_num(f));
        return NULL;
    }
    if (o.pose && o.pose->file != f) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "the pose is of another file");
        return NULL;
    }

    r = niffi_calloc(&o.allocator, 1, sizeof *r);
    if (!r) goto oom;
    r->allocator_ = niffi_allocator_of(&o.allocator);
    r->width = o.width;
    r->height = o.height;
    size_t pixels = (size_t)o.width * o.height;
    r->rgba = niffi_malloc(RA(r), pixels * 4);
    t.depth = niffi_malloc(RA(r), pixels * sizeof(float));
    t.drawn = niffi_calloc(RA(r), pixels, 1);
    if (!r->rgba || !t.depth || !t.drawn) goto oom;

    niff_view_opts vo;
    memset(&vo, 0, sizeof vo);
    vo.lod = o.lod;
    vo.eval = o.eval;
    vo.eval.simd = NIFF_SIMD_PORTABLE; /* the same skinning on every CPU */
    vo.max_alloc = o.max_alloc;
    vo.allocator = r->allocator_;
    scene = niff_view_create(f, &vo, err);
    if (!scene) return fail(r, scene, own_pose, &t);

    const niff_pose *pose = o.pose;
    if (!pose) {
        niff_pose_opts po;
        memset(&po, 0, sizeof po);
        po.allocator = r->allocator_;
        own_pose = niff_pose_create(f, &po, err);
        if (!own_pose) return fail(r, scene, own_pose, &t);
        niff_pose_set_time(own_pose, o.time);
        niff_pose_update(own_pose);
        pose = own_pose;
    }
    r->time = pose->time;
    niff_view_pose(scene, pose->world, pose->time);
    for (uint32_t i = 0; i < scene->note_num; i++)
        niffi_render_note(r, "%s", scene->note[i].message);
    if (scene->note_count > scene->note_num)
        niffi_render_note(r, "%u more note(s) of the scene not shown",
                          (unsigned)(scene->note_count - scene->note_num));
    for (uint32_t i = 0; i < pose->warnings.diag_num; i++)
        niffi_render_note(r, "pose: %s", pose->warnings.diag[i].message);

    if (niffi_render_camera(r, scene, pose->world, &o, &cam, err) != 0)
        return fail(r, scene, own_pose, &t);
    memset(&c, 0, sizeof c);
    c.r = r;
    c.f = f;
    c.scene = scene;
    c.cam = &cam;
    c.o = &o;
    c.default_light = !file_has_dir_light(f);
    if (c.default_light && o.shading == NIFF_RENDER_SHADING_MATERIAL)
        niffi_render_note(r, "the file has no DirLight: lit Mats take a default light "
                             "(ambient 0.35, 0.75 from above the camera's left)");
    t.width = o.width;
    t.height = o.height;
    t.rgba = r->rgba;
    draw_with(&c, &t, &cam);
    /* the file's first Cam by default, unless nothing can be seen through it */
    if (o.camera_mode == NIFF_RENDER_CAMERA_DEFAULT && cam.mode == NIFF_RENDER_CAMERA_CAM &&
        r->pixels_drawn == 0 && scene_has_triangles(scene)) {
        niffi_render_note(r,
                          "nothing can be seen through Cam %u (every triangle culled or out "
                          "of view): the automatic view is used",
                          (unsigned)cam.index);
        niffi_render_auto_camera(scene, (double)r->width / r->height, &cam);
        draw_with(&c, &t, &cam);
    }
    r->camera_mode = cam.mode;
    r->camera = cam.index;
    memcpy(r->view, cam.view, sizeof r->view);
    memcpy(r->projection, cam.projection, sizeof r->projection);

    niffi_free(RA(r), t.depth);
    niffi_free(RA(r), t.drawn);
    niff_view_free(scene);
    niff_pose_free(own_pose);
    return r;
oom:
    niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory for the picture");
    return fail(r, scene, own_pose, &t);
}

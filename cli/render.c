/* niff render FILE -o OUT.png: a picture of the posed scene, drawn by
 * niff_render_scene (include/niff/render.h); one per frame, or a contact
 * sheet of frames with their numbers written under them (cli/render.c's
 * small digit font). Options and output: docs/cli.md. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <niff/eval.h>
#include <niff/render.h>

#include "cli.h"
#include "json.h"

#define RENDER_USAGE                                                                   \
    "FILE [-o OUT.png] [--json] [--time T] [--size WxH] [--camera N | --auto]\n"       \
    "       [--background R,G,B[,A]] [--shading default|normals|parts|weights=NODE]\n" \
    "       [--frames A:B[:STEP] (--sheet COLSxROWS | -o 'OUT_%03d.png')] [--lod N]\n" \
    "       [--morph-angle=axis-dot|interior] [--morph-interp=linear|nearest]"

static const char render_help[] =
    "Draws the scene posed at a time as a PNG picture, on the CPU (the same\n"
    "pixels on every machine): every Shape with its Mat's colours, vertex and\n"
    "triangle colours, first texture (wrap, mirror, clamp; point or bilinear\n"
    "filter) and alpha, Lambert-lit by the file's Lights where the Mat is lit\n"
    "(a default light where the file has no DirLight), z-buffered, back faces\n"
    "culled as the Shape says.\n"
    "\n"
    "  -o OUT.png          the picture (- : standard output); with --frames and\n"
    "                      no --sheet a pattern with one %d (e.g. out_%03d.png):\n"
    "                      one PNG per frame, named by its frame number\n"
    "  --json              print what was drawn: the picture's size, the time,\n"
    "                      the camera (column-major view and projection\n"
    "                      matrices, glTF conventions), triangles and pixels\n"
    "                      drawn, notes\n"
    "  --time T            the frame to pose at (as niff pose; default 0)\n"
    "  --size WxH          the picture's size in pixels (default 640x480; with\n"
    "                      --sheet each cell's)\n"
    "  --camera N          look through Cam N of the file\n"
    "  --auto              a 3/4 view from above framing the posed scene (the\n"
    "                      default where no Cam has an eye Obj; else the first\n"
    "                      such Cam is)\n"
    "  --background R,G,B[,A]   0-255 each, A 255 if left out (default: 0,0,0,0,\n"
    "                      transparent where nothing is drawn)\n"
    "  --shading S         default: the file's materials; normals: the world\n"
    "                      normal as colour; parts: FullWeightedPart blue,\n"
    "                      WeightedPart orange, MorphPart purple, other geometry\n"
    "                      grey; weights=NODE: NODE's weight per vertex, 0 blue,\n"
    "                      0.5 green, 1 red (NODE: a name, or obj:I, joint:I, ...)\n"
    "  --frames A:B[:STEP] the frames A, A+STEP, ... up to B (whole numbers)\n"
    "  --sheet COLSxROWS   with --frames: one PNG of COLS x ROWS cells, the frame\n"
    "                      number under each\n"
    "  --lod N             which LOD level keeps its geometry (default 0)\n"
    "  --morph-angle=A, --morph-interp=I    as niff pose\n";

typedef struct render_args {
    const char *file, *out, *weights;
    int json, have_frames, have_sheet, have_camera, is_auto;
    niff_render_opts opts;
    uint32_t first, last, step, cols, rows;
} render_args;

static int usage(const char *fmt, const char *arg)
{
    char msg[512];
    snprintf(msg, sizeof msg, fmt, arg);
    return cli_usage_error("render", RENDER_USAGE, "%s", msg);
}

static int parse_u32(const char *s, char stop, const char **end, uint32_t *out)
{
    char *e;
    unsigned long v;
    if (*s < '0' || *s > '9') return 0;
    errno = 0;
    v = strtoul(s, &e, 10);
    if (errno == ERANGE || v > 0xffffffffUL || *e != stop) return 0;
    *out = (uint32_t)v;
    if (end) *end = e;
    return 1;
}

/* "WxH" */
static int parse_size(const char *s, uint32_t *w, uint32_t *h)
{
    const char *e;
    return parse_u32(s, 'x', &e, w) && parse_u32(e + 1, '\0', NULL, h) && *w > 0 && *h > 0;
}

static int parse_frames(const char *s, render_args *a)
{
    const char *e;
    a->step = 1;
    if (!parse_u32(s, ':', &e, &a->first)) return 0;
    s = e + 1;
    if (parse_u32(s, '\0', NULL, &a->last)) return a->last >= a->first;
    if (!parse_u32(s, ':', &e, &a->last) || !parse_u32(e + 1, '\0', NULL, &a->step)) return 0;
    return a->last >= a->first && a->step > 0;
}

static int parse_background(const char *s, uint8_t out[4])
{
    uint32_t v[4] = {0, 0, 0, 255};
    int n = 0;
    for (;;) {
        const char *e;
        if (n == 4) return 0;
        if (parse_u32(s, ',', &e, &v[n])) {
            s = e + 1;
        } else if (parse_u32(s, '\0', NULL, &v[n])) {
            n++;
            break;
        } else {
            return 0;
        }
        if (v[n++] > 255) return 0;
    }
    if (n < 3 || v[n - 1] > 255) return 0;
    for (int k = 0; k < 4; k++) out[k] = (uint8_t)v[k];
    return 1;
}

static int parse_float(const char *s, float *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v) || fabs(v) > 3.4e38) return 0;
    *out = (float)v;
    return 1;
}

/* One %d (with flags and width: %03d) and no other conversion. */
static int is_pattern(const char *s)
{
    int n = 0;
    for (const char *p = s; *p; p++) {
        if (*p != '%') continue;
        if (p[1] == '%') {
            p++;
            continue;
        }
        p++;
        while (*p == '0' || *p == '-') p++;
        while (*p >= '0' && *p <= '9') p++;
        if (*p != 'd') return -1;
        n++;
    }
    return n == 1 ? 1 : n == 0 ? 0 : -1;
}

static int parse_args(int argc, char **argv, render_args *a)
{
    int operands = 0, done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *val = NULL, *eq;
        char name[32];
        if (done || arg[0] != '-' || arg[1] == '\0') {
            if (operands++) return usage("unexpected argument '%s'", arg);
            a->file = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            done = 1;
            continue;
        }
        if (cli_is_help(arg)) {
            printf("usage: niff render %s\n\n%s", RENDER_USAGE, render_help);
            return CLI_HELP_SHOWN;
        }
        eq = strchr(arg, '=');
        if (eq && (size_t)(eq - arg) < sizeof name) {
            memcpy(name, arg, (size_t)(eq - arg));
            name[eq - arg] = '\0';
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", arg);
        }
        if (strcmp(name, "--json") == 0 || strcmp(name, "--auto") == 0) {
            if (val) return usage("option '%s' takes no value", name);
            if (name[2] == 'j')
                a->json = 1;
            else
                a->is_auto = 1;
            continue;
        }
        static const char *const valued[] = {
            "-o",        "--output", "--time",  "--size",        "--camera",       "--background",
            "--shading", "--frames", "--sheet", "--morph-angle", "--morph-interp", "--lod",
            NULL};
        int known = 0;
        for (int k = 0; valued[k]; k++) known |= strcmp(name, valued[k]) == 0;
        if (!known) return usage("unknown option '%s'", arg);
        if (!val) {
            if (i + 1 >= argc) return usage("option '%s' needs a value", name);
            val = argv[++i];
        }
        niff_render_opts *o = &a->opts;
        if (strcmp(name, "-o") == 0 || strcmp(name, "--output") == 0) {
            a->out = val;
        } else if (strcmp(name, "--time") == 0) {
            if (!parse_float(val, &o->time)) return usage("--time: '%s' is not a number", val);
        } else if (strcmp(name, "--size") == 0) {
            if (!parse_size(val, &o->width, &o->height) || o->width > NIFF_RENDER_MAX_SIDE ||
                o->height > NIFF_RENDER_MAX_SIDE)
                return usage("--size: '%s' is not WxH (1 to 16384 each)", val);
        } else if (strcmp(name, "--camera") == 0) {
            if (!parse_u32(val, '\0', NULL, &o->camera))
                return usage("--camera: '%s' is not a Cam index", val);
            a->have_camera = 1;
        } else if (strcmp(name, "--background") == 0) {
            if (!parse_background(val, o->background))
                return usage("--background: '%s' is not R,G,B or R,G,B,A (0-255 each)", val);
        } else if (strcmp(name, "--shading") == 0) {
            if (strcmp(val, "default") == 0)
                o->shading = NIFF_RENDER_SHADING_MATERIAL;
            else if (strcmp(val, "normals") == 0)
                o->shading = NIFF_RENDER_SHADING_NORMALS;
            else if (strcmp(val, "parts") == 0)
                o->shading = NIFF_RENDER_SHADING_PARTS;
            else if (strncmp(val, "weights=", 8) == 0 && val[8]) {
                o->shading = NIFF_RENDER_SHADING_WEIGHTS;
                a->weights = val + 8;
            } else
                return usage("--shading: '%s' is not default, normals, parts or weights=NODE", val);
        } else if (strcmp(name, "--frames") == 0) {
            if (!parse_frames(val, a)) return usage("--frames: '%s' is not A:B or A:B:STEP", val);
            a->have_frames = 1;
        } else if (strcmp(name, "--sheet") == 0) {
            if (!parse_size(val, &a->cols, &a->rows) || a->cols > 64 || a->rows > 64)
                return usage("--sheet: '%s' is not COLSxROWS (1 to 64 each)", val);
            a->have_sheet = 1;
        } else if (strcmp(name, "--lod") == 0) {
            if (!parse_u32(val, '\0', NULL, &o->lod))
                return usage("--lod: '%s' is not a number", val);
        } else if (strcmp(name, "--morph-angle") == 0) {
            if (strcmp(val, "axis-dot") == 0)
                o->eval.morph_angle = NIFF_MORPH_ANGLE_AXIS_DOT;
            else if (strcmp(val, "interior") == 0)
                o->eval.morph_angle = NIFF_MORPH_ANGLE_INTERIOR;
            else
                return usage("--morph-angle: '%s' is neither axis-dot nor interior", val);
        } else {
            if (strcmp(val, "linear") == 0)
                o->eval.morph_interp = NIFF_MORPH_INTERP_LINEAR;
            else if (strcmp(val, "nearest") == 0)
                o->eval.morph_interp = NIFF_MORPH_INTERP_NEAREST;
            else
                return usage("--morph-interp: '%s' is neither linear nor nearest", val);
        }
    }
    if (!a->file) return usage("missing %s", "FILE");
    if (!a->out && !a->json) return usage("%s", "give -o OUT.png or --json");
    if (a->have_camera && a->is_auto) return usage("%s", "--camera and --auto exclude each other");
    a->opts.camera_mode = a->have_camera ? NIFF_RENDER_CAMERA_CAM
                          : a->is_auto   ? NIFF_RENDER_CAMERA_AUTO
                                         : NIFF_RENDER_CAMERA_DEFAULT;
    int pattern = a->out ? is_pattern(a->out) : 0;
    if (pattern < 0)
        return usage("-o '%s': a pattern holds one %%d (e.g. out_%%03d.png) and no other %%",
                     a->out);
    if (a->have_sheet && !a->have_frames) return usage("%s", "--sheet needs --frames A:B");
    if (a->have_frames && a->out && !a->have_sheet && !pattern)
        return usage("-o '%s': --frames without --sheet writes one PNG per frame: give a name "
                     "with %%d (e.g. out_%%03d.png)",
                     a->out);
    if (pattern && (!a->have_frames || a->have_sheet))
        return usage("-o '%s': a %%d name is for --frames without --sheet", a->out);
    if (a->out && a->json && cli_is_stdio(a->out))
        return usage("%s", "-o - and --json would both write to standard output");
    return CLI_OK;
}

/* ------------------------------------------------------------ the digit font */

/* 3 x 5 digits, a row of three bits each (the top row first), drawn
 * `scale` times over. */
static const uint16_t digit_font[10] = {
    075557, 022222, 071747, 071717, 055711, 074717, 074757, 071111, 075757, 075717,
};
#define FONT_SCALE 2
#define LABEL_H    (5 * FONT_SCALE + 6)

static void draw_number(uint8_t *rgba, uint32_t width, uint32_t height, uint32_t x0, uint32_t y0,
                        uint32_t n)
{
    char text[16];
    int len = snprintf(text, sizeof text, "%u", (unsigned)n);
    for (int i = 0; i < len; i++) {
        uint16_t g = digit_font[text[i] - '0'];
        for (uint32_t row = 0; row < 5; row++)
            for (uint32_t col = 0; col < 3; col++) {
                if (!((g >> (3 * (4 - row) + (2 - col))) & 1u)) continue;
                for (uint32_t sy = 0; sy < FONT_SCALE; sy++)
                    for (uint32_t sx = 0; sx < FONT_SCALE; sx++) {
                        uint32_t x = x0 + (uint32_t)i * 4 * FONT_SCALE + col * FONT_SCALE + sx;
                        uint32_t y = y0 + row * FONT_SCALE + sy;
                        if (x >= width || y >= height) continue;
                        memset(&rgba[4 * ((size_t)y * width + x)], 255, 4);
                    }
            }
    }
}

/* ------------------------------------------------------------ output */

static void json_picture(json_writer *w, const niff_render *r)
{
    json_begin_object(w, "image");
    json_u32(w, "width", r->width);
    json_u32(w, "height", r->height);
    json_end_object(w);
    json_f32(w, "time", r->time);
    json_begin_object(w, "camera");
    json_string(w, "source", r->camera_mode == NIFF_RENDER_CAMERA_CAM ? "cam" : "auto");
    if (r->camera == NIFF_NONE)
        json_null(w, "index");
    else
        json_u32(w, "index", r->camera);
    json_begin_array(w, "view");
    for (int k = 0; k < 16; k++) json_f32(w, NULL, r->view[k]);
    json_end_array(w);
    json_begin_array(w, "projection");
    for (int k = 0; k < 16; k++) json_f32(w, NULL, r->projection[k]);
    json_end_array(w);
    json_end_object(w);
    json_u64(w, "triangles_drawn", r->triangles_drawn);
    json_u64(w, "pixels_drawn", r->pixels_drawn);
    json_begin_array(w, "notes");
    for (uint32_t i = 0; i < r->note_num; i++) json_string(w, NULL, r->note[i].message);
    json_end_array(w);
}

static int write_png(const char *name, const char *path, const uint8_t *rgba, uint32_t w,
                     uint32_t h)
{
    niff_error err;
    size_t size;
    void *png = niff_render_png(rgba, w, h, &size, &err);
    if (!png) {
        cli_print_diagnostic(stderr, name, &err);
        return CLI_INVALID;
    }
    int rc = cli_write(path, png, size);
    free(png);
    return rc;
}

static void print_notes(const char *name, const niff_render *r)
{
    for (uint32_t i = 0; i < r->note_num; i++)
        fprintf(stderr, "%s: note: %s\n", name, r->note[i].message);
    if (r->note_count > r->note_num)
        fprintf(stderr, "%s: note: %u more not shown\n", name,
                (unsigned)(r->note_count - r->note_num));
}

/* ------------------------------------------------------------ main */

int cli_render(int argc, char **argv)
{
    render_args a;
    niff_error err;
    niff_file *f = NULL;
    niff_render **pics = NULL;
    uint8_t *sheet = NULL;
    char *path = NULL;
    uint32_t count = 1, k;
    int rc;
    memset(&a, 0, sizeof a);
    rc = parse_args(argc, argv, &a);
    if (rc != CLI_OK) return rc == CLI_HELP_SHOWN ? CLI_OK : rc;
    const char *name = cli_input_name(a.file);
    if (a.out && !niff_render_png_available()) {
        fprintf(stderr,
                "%s: error E1103: this build of niff writes no PNG (built without "
                "libspng); --json alone still renders\n",
                name);
        return CLI_INVALID;
    }
    f = cli_read(a.file);
    if (!f) return CLI_INVALID;
    rc = CLI_INVALID;
    if (a.weights) {
        uint32_t node = niff_node_find(f, a.weights);
        if (node == NIFF_NONE) {
            rc = cli_usage_error_in("render", RENDER_USAGE, name,
                                    "--shading weights=%s: no such node (a name from the "
                                    "NameList, or obj:I, chain_root:I, joint:I, effector:I)",
                                    a.weights);
            goto done;
        }
        a.opts.weight_node = node;
    }
    if (a.have_camera && a.opts.camera >= f->cam_list.cam_num) {
        uint32_t n = f->cam_list.cam_num;
        if (n == 0)
            rc = cli_usage_error_in("render", RENDER_USAGE, name, "--camera %u, but it has no Cam",
                                    (unsigned)a.opts.camera);
        else
            rc = cli_usage_error_in("render", RENDER_USAGE, name,
                                    "--camera %u, but it has %u Cam(s) (0-%u)",
                                    (unsigned)a.opts.camera, (unsigned)n, (unsigned)(n - 1));
        goto done;
    }
    if (a.have_frames) count = (a.last - a.first) / a.step + 1;
    if (a.have_sheet && count > a.cols * a.rows) {
        fprintf(stderr, "%s: note: %u frames, %u cells: the first %u are drawn\n", name,
                (unsigned)count, (unsigned)(a.cols * a.rows), (unsigned)(a.cols * a.rows));
        count = a.cols * a.rows;
    }
    if (count > 100000) {
        rc = usage("--frames: %s pictures are too many (at most 100000)", "more than 100000");
        goto done;
    }
    pics = calloc(count, sizeof *pics);
    if (!pics) goto oom;
    for (k = 0; k < count; k++) {
        a.opts.time = a.have_frames ? (float)(a.first + k * a.step) : a.opts.time;
        pics[k] = niff_render_scene(f, &a.opts, &err);
        if (!pics[k]) {
            cli_print_diagnostic(stderr, name, &err);
            goto done;
        }
        if (k == 0 || !a.have_frames) print_notes(name, pics[k]);
    }

    if (a.out && a.have_sheet) {
        uint32_t cw = pics[0]->width, ch = pics[0]->height + LABEL_H;
        uint32_t sw = cw * a.cols, sh = ch * a.rows;
        if ((uint64_t)sw * sh > ((uint64_t)1 << 28)) {
            rc = usage("--sheet: a sheet of %s pixels is too large", "more than 2^28");
            goto done;
        }
        sheet = calloc((size_t)sw * sh, 4);
        if (!sheet) goto oom;
        for (size_t i = 0; i < (size_t)sw * sh; i++) memcpy(&sheet[4 * i], a.opts.background, 4);
        for (k = 0; k < count; k++) {
            uint32_t x0 = (k % a.cols) * cw, y0 = (k / a.cols) * ch;
            for (uint32_t y = 0; y < pics[k]->height; y++)
                memcpy(&sheet[4 * ((size_t)(y0 + y) * sw + x0)],
                       &pics[k]->rgba[4 * (size_t)y * pics[k]->width], 4 * (size_t)cw);
            for (uint32_t y = y0 + pics[k]->height; y < y0 + ch; y++)
                for (uint32_t x = x0; x < x0 + cw; x++) {
                    uint8_t *p = &sheet[4 * ((size_t)y * sw + x)];
                    p[0] = p[1] = p[2] = 32;
                    p[3] = 255;
                }
            draw_number(sheet, sw, sh, x0 + 3, y0 + pics[k]->height + 3, a.first + k * a.step);
        }
        if (write_png(name, a.out, sheet, sw, sh) != CLI_OK) goto done;
    } else if (a.out && a.have_frames) {
        size_t n = strlen(a.out) + 32;
        path = malloc(n);
        if (!path) goto oom;
        for (k = 0; k < count; k++) {
#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
            snprintf(path, n, a.out, (int)(a.first + k * a.step));
#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic pop
#endif
            if (write_png(name, path, pics[k]->rgba, pics[k]->width, pics[k]->height) != CLI_OK)
                goto done;
        }
    } else if (a.out) {
        if (write_png(name, a.out, pics[0]->rgba, pics[0]->width, pics[0]->height) != CLI_OK)
            goto done;
    }

    if (a.json) {
        json_writer w;
        json_init(&w, stdout);
        json_begin_object(&w, NULL);
        json_string(&w, "file", name);
        if (!a.have_frames) {
            json_picture(&w, pics[0]);
        } else {
            if (a.have_sheet) {
                json_begin_object(&w, "sheet");
                json_u32(&w, "columns", a.cols);
                json_u32(&w, "rows", a.rows);
                json_u32(&w, "width", pics[0]->width * a.cols);
                json_u32(&w, "height", (pics[0]->height + LABEL_H) * a.rows);
                json_end_object(&w);
            }
            json_begin_array(&w, "frames");
            for (k = 0; k < count; k++) {
                json_begin_object(&w, NULL);
                json_picture(&w, pics[k]);
                json_end_object(&w);
            }
            json_end_array(&w);
        }
        json_end_object(&w);
        json_finish(&w);
        if (fflush(stdout) != 0) goto done;
    }
    rc = CLI_OK;
    goto done;
oom:
    cli_report(name, NIFF_E_OUT_OF_MEMORY, "out of memory");
done:
    for (k = 0; pics && k < count; k++) niff_render_free(pics[k]);
    free(pics);
    free(sheet);
    free(path);
    niff_free(f);
    return rc;
}

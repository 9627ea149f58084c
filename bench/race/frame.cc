// Whole-frame race, one process, one thread: ozz-animation 0.16.0 (SamplingJob + LocalToModelJob +
// skinning matrices + SkinningJob) against niff's public API (niff_pose_set_time +
// niff_pose_update + niff_envelope_evaluate), same rig, same clip, same mesh.
//
// The clip: niff poses the file at every whole frame 0 .. end (IK, constraints and all); each
// node's local matrix inv(world[parent]) * world[node] is split into translation, rotation and
// scale and becomes one ozz key per frame, so ozz plays niff's motion baked (ozz has no NIFF IK
// chains, constraints or per-axis inherited scale; it gets their result). The check: at every
// whole frame ozz's model matrices equal niff's world matrices within 1e-4 (relative to
// max(1, |entry|)); between frames ozz blends quaternions where niff interpolates the file's own
// curves, and that difference is printed too.
//
// The mesh: a real file's envelope 0 (ozz gets each vertex in bind space = niff's output at
// frame 0, the part's nodes as joint indices, the file's weights, joint matrices
// model * inverse(model at frame 0)), or with --skin N K a synthetic skin of N vertices around
// the skeleton's bones, k = K nodes a vertex (see make_skin).
//
// Usage: frame FILE.niff [SECONDS]            the file's own envelope 0
//        frame FILE.niff --skin N K [SECONDS] a synthetic skin (K = 1, 2 or 4)
// Prints one line: per-part and whole-frame medians (us per frame) for both, niff/ozz, and the
// checks. Build and run: bench/race.sh (never inside the CMake build: ozz is not a dependency).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "ozz/animation/offline/animation_builder.h"
#include "ozz/animation/offline/raw_animation.h"
#include "ozz/animation/offline/raw_skeleton.h"
#include "ozz/animation/offline/skeleton_builder.h"
#include "ozz/animation/runtime/animation.h"
#include "ozz/animation/runtime/local_to_model_job.h"
#include "ozz/animation/runtime/sampling_job.h"
#include "ozz/animation/runtime/skeleton.h"
#include "ozz/base/maths/simd_math.h"
#include "ozz/base/maths/soa_transform.h"
#include "ozz/base/span.h"
#include "ozz/geometry/runtime/skinning_job.h"
#include <niff/build.h>
#include <niff/eval.h>
#include <niff/niff.h>

namespace oa = ozz::animation;
namespace om = ozz::math;

static double now()
{
    timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
static void die(const char *what, const char *msg)
{
    fprintf(stderr, "frame: %s: %s\n", what, msg);
    exit(1);
}

// ---------------------------------------------------------------- 3x4 affine matrices in double
struct M34 {
    double m[3][4];
};
static M34 from_niff(const niff_mat34 &a)
{
    M34 o;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) o.m[r][c] = a.m[r][c];
    return o;
}
static M34 mul(const M34 &a, const M34 &b)
{
    M34 o;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++) {
            o.m[r][c] = a.m[r][0] * b.m[0][c] + a.m[r][1] * b.m[1][c] + a.m[r][2] * b.m[2][c];
            if (c == 3) o.m[r][c] += a.m[r][3];
        }
    return o;
}
static M34 inverse(const M34 &a)
{
    const double(*m)[4] = a.m;
    double c[3][3] = {{m[1][1] * m[2][2] - m[1][2] * m[2][1], m[0][2] * m[2][1] - m[0][1] * m[2][2],
                       m[0][1] * m[1][2] - m[0][2] * m[1][1]},
                      {m[1][2] * m[2][0] - m[1][0] * m[2][2], m[0][0] * m[2][2] - m[0][2] * m[2][0],
                       m[0][2] * m[1][0] - m[0][0] * m[1][2]},
                      {m[1][0] * m[2][1] - m[1][1] * m[2][0], m[0][1] * m[2][0] - m[0][0] * m[2][1],
                       m[0][0] * m[1][1] - m[0][1] * m[1][0]}};
    double det = m[0][0] * c[0][0] + m[0][1] * c[1][0] + m[0][2] * c[2][0];
    if (!(fabs(det) > 1e-300)) die("inverse", "a singular world matrix");
    M34 o;
    for (int r = 0; r < 3; r++) {
        for (int k = 0; k < 3; k++) o.m[r][k] = c[r][k] / det;
        o.m[r][3] = -(o.m[r][0] * m[0][3] + o.m[r][1] * m[1][3] + o.m[r][2] * m[2][3]);
    }
    return o;
}
static om::Float4x4 to_ozz(const M34 &a)
{
    om::Float4x4 o;
    for (int c = 0; c < 4; c++)
        o.cols[c] = om::simd_float4::Load((float)a.m[0][c], (float)a.m[1][c], (float)a.m[2][c],
                                          c == 3 ? 1.0f : 0.0f);
    return o;
}
static void ozz_get(const om::Float4x4 &m, float out[4][4])
{ // out[c][r]
    for (int c = 0; c < 4; c++) om::StorePtrU(m.cols[c], out[c]);
}

// The local matrix as translation, rotation, scale (a negative determinant flips X's scale).
static om::Transform decompose(const M34 &l)
{
    om::Transform t;
    double s[3], r[3][3];
    for (int c = 0; c < 3; c++)
        s[c] = sqrt(l.m[0][c] * l.m[0][c] + l.m[1][c] * l.m[1][c] + l.m[2][c] * l.m[2][c]);
    double det = l.m[0][0] * (l.m[1][1] * l.m[2][2] - l.m[1][2] * l.m[2][1]) -
                 l.m[0][1] * (l.m[1][0] * l.m[2][2] - l.m[1][2] * l.m[2][0]) +
                 l.m[0][2] * (l.m[1][0] * l.m[2][1] - l.m[1][1] * l.m[2][0]);
    if (det < 0) s[0] = -s[0];
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < 3; k++) r[k][c] = s[c] != 0 ? l.m[k][c] / s[c] : (k == c);
    double w, x, y, z, tr = r[0][0] + r[1][1] + r[2][2];
    if (tr > 0) {
        double q = sqrt(tr + 1.0) * 2;
        w = 0.25 * q, x = (r[2][1] - r[1][2]) / q, y = (r[0][2] - r[2][0]) / q,
        z = (r[1][0] - r[0][1]) / q;
    } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
        double q = sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2;
        w = (r[2][1] - r[1][2]) / q, x = 0.25 * q, y = (r[0][1] + r[1][0]) / q,
        z = (r[0][2] + r[2][0]) / q;
    } else if (r[1][1] > r[2][2]) {
        double q = sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2;
        w = (r[0][2] - r[2][0]) / q, x = (r[0][1] + r[1][0]) / q, y = 0.25 * q,
        z = (r[1][2] + r[2][1]) / q;
    } else {
        double q = sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2;
        w = (r[1][0] - r[0][1]) / q, x = (r[0][2] + r[2][0]) / q, y = (r[1][2] + r[2][1]) / q,
        z = 0.25 * q;
    }
    double n = sqrt(w * w + x * x + y * y + z * z);
    t.translation = om::Float3((float)l.m[0][3], (float)l.m[1][3], (float)l.m[2][3]);
    t.rotation = om::Quaternion((float)(x / n), (float)(y / n), (float)(z / n), (float)(w / n));
    t.scale = om::Float3((float)s[0], (float)s[1], (float)s[2]);
    return t;
}

static M34 compose(const om::Transform &t)
{
    double x = t.rotation.x, y = t.rotation.y, z = t.rotation.z, w = t.rotation.w;
    double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                      {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                      {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    double s[3] = {t.scale.x, t.scale.y, t.scale.z},
           p[3] = {t.translation.x, t.translation.y, t.translation.z};
    M34 o;
    for (int a = 0; a < 3; a++) {
        for (int c = 0; c < 3; c++) o.m[a][c] = r[a][c] * s[c];
        o.m[a][3] = p[a];
    }
    return o;
}
static double maxdiff(const M34 &a, const M34 &b)
{
    double d = 0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 4; c++)
            d = std::max(d, fabs(a.m[r][c] - b.m[r][c]) / std::max(1.0, fabs(b.m[r][c])));
    return d;
}

// ------------------------------------------------------------------------------------ timing
static volatile float sink;
// A measurement: a loop of `calls` calls of one thing; returns seconds per call.
struct Meter {
    std::function<void(long)> run;
    long calls = 1;
    std::vector<double> t;
    explicit Meter(std::function<void(long)> f) : run(std::move(f))
    {
    }
    double once()
    {
        double a = now();
        run(calls);
        return (now() - a) / calls;
    }
};
// Every meter in turn, batches of about 0.2 ms (shorter than a time slice of the busy machine),
// round after round for `seconds` (at least 31
// rounds), so that the machine's load hits all of them alike; medians in us.
static std::vector<double> measure(std::vector<Meter> &ms, double seconds)
{
    for (Meter &m : ms) {
        m.run(16); // warm
        while (m.once() * m.calls < 2e-4 && m.calls < (1L << 24)) m.calls *= 2;
    }
    double start = now();
    for (int round = 0; round < 31 || now() - start < seconds; round++)
        for (Meter &m : ms) m.t.push_back(m.once());
    std::vector<double> med;
    for (Meter &m : ms) {
        std::sort(m.t.begin(), m.t.end());
        med.push_back(m.t[m.t.size() / 2] * 1e6);
    }
    return med;
}

// ----------------------------------------------------------------------------------------- mesh
// One ozz SkinningJob's worth of vertices (every vertex with k influences), and where each
// vertex's position lands in niff's output buffer.
struct Group {
    int k = 0;
    std::vector<float> pos, nrm, w, opos, onrm; // bind space; w: k - 1 a vertex
    std::vector<uint16_t> idx;                  // ozz joint indices, k a vertex
    std::vector<size_t> nx, ny, nz;             // niff output offsets of each position
    ozz::geometry::SkinningJob job;
};

struct Rig {
    niff_file *file = nullptr;
    niff_pose *pose = nullptr;
    niff_file *skin_file = nullptr; // the synthetic skin's envelope (node ids of `file`)
    niff_compiled_envelope *env = nullptr;
    float *out = nullptr;
    uint32_t end = 0;                // last frame of the clip
    std::vector<std::vector<M34>> W; // niff world, per whole frame, per node
    std::vector<int> joint_of;       // node id -> ozz joint
    std::vector<uint32_t> node_of;   // ozz joint -> node id
    ozz::unique_ptr<oa::Skeleton> skeleton;
    ozz::unique_ptr<oa::Animation> animation;
    std::vector<om::Float4x4> inv_bind, skin_mats, models;
    std::vector<std::vector<om::Transform>> keys; // per whole frame, per ozz joint: the raw keys
    std::vector<uint16_t> used;                   // ozz joints the mesh uses
    std::vector<uint32_t> detached;               // nodes ozz gets without their parent (see bake)
    std::vector<Group> groups;
    size_t vertices = 0;
    int one_copy_parts = 0, weighted_parts = 0;
};

static uint32_t clip_end(const niff_file *f)
{
    uint32_t end = 0;
    for (uint32_t i = 0; i < f->anim_list.anim_group_num; i++) {
        const niff_anim_group *g = &f->anim_list.anim_group[i];
        for (uint32_t k = 0; k < g->anim_num; k++) end = std::max(end, g->anim[k].key);
        if (g->anim_type == 2 && g->anim_num > 0) end = std::max(end, g->anim_num - 1); /* FULL */
#define LAST(m) \
    for (uint32_t k = 0; k < g->m##_num; k++) end = std::max(end, g->m[k].key)
        LAST(rotate_x);
        LAST(rotate_y);
        LAST(rotate_z);
        LAST(translation);
        LAST(classical_scale);
        LAST(unique_scale);
        LAST(rotate_axis);
        LAST(orientation_xy);
#undef LAST
    }
    return end;
}

// The skeleton (niff's hierarchy, pose->parent) and the clip baked at every whole frame.
static void bake(Rig &R)
{
    niff_pose *p = R.pose;
    uint32_t n = p->node_num;
    R.W.resize(R.end + 1);
    for (uint32_t fr = 0; fr <= R.end; fr++) {
        niff_pose_set_time(p, (float)fr);
        niff_pose_update(p);
        R.W[fr].resize(n);
        for (uint32_t i = 0; i < n; i++) R.W[fr][i] = from_niff(p->world[i]);
    }
    // ozz's parent of each node: niff's, except where the local matrix is no translation, rotation
    // and scale (a child of a node with a per-axis unique scale, which niff hands down without
    // shear and a matrix product cannot): such a node hangs from nothing, its world motion baked.
    std::vector<uint32_t> parent(p->parent, p->parent + n);
    auto local = [&](uint32_t fr, uint32_t i) {
        uint32_t par = parent[i];
        return par == NIFF_NONE ? R.W[fr][i] : mul(inverse(R.W[fr][par]), R.W[fr][i]);
    };
    for (uint32_t i = 0; i < n; i++)
        for (uint32_t fr = 0; fr <= R.end && parent[i] != NIFF_NONE; fr++) {
            M34 l = local(fr, i);
            if (maxdiff(compose(decompose(l)), l) > 1e-5)
                parent[i] = NIFF_NONE, R.detached.push_back(i);
        }
    oa::offline::RawSkeleton raw;
    std::vector<std::vector<uint32_t>> kids(n);
    std::vector<uint32_t> roots;
    for (uint32_t i = 0; i < n; i++)
        (parent[i] == NIFF_NONE ? roots : kids[parent[i]]).push_back(i);
    struct Fill {
        static void go(oa::offline::RawSkeleton::Joint &j, uint32_t i,
                       const std::vector<std::vector<uint32_t>> &kids, const om::Transform &rest)
        {
            j.name = std::to_string(i);
            j.transform = rest;
            j.children.resize(kids[i].size());
            for (size_t c = 0; c < kids[i].size(); c++)
                go(j.children[c], kids[i][c], kids, om::Transform::identity());
        }
    };
    raw.roots.resize(roots.size());
    for (size_t r = 0; r < roots.size(); r++)
        Fill::go(raw.roots[r], roots[r], kids, om::Transform::identity());
    R.skeleton = oa::offline::SkeletonBuilder()(raw);
    if (!R.skeleton) die("ozz", "SkeletonBuilder failed");
    int nj = R.skeleton->num_joints();
    R.joint_of.assign(n, -1);
    R.node_of.resize(nj);
    for (int j = 0; j < nj; j++) {
        uint32_t id = (uint32_t)atoi(R.skeleton->joint_names()[j]);
        R.node_of[j] = id;
        R.joint_of[id] = j;
    }
    oa::offline::RawAnimation ra;
    ra.duration = R.end > 0 ? (float)R.end : 1.0f;
    ra.tracks.resize(nj);
    R.keys.assign(R.end + 1, std::vector<om::Transform>(nj));
    for (int j = 0; j < nj; j++) {
        om::Quaternion prev = om::Quaternion::identity();
        for (uint32_t fr = 0; fr <= R.end; fr++) {
            om::Transform t = decompose(local(fr, R.node_of[j]));
            om::Quaternion q = t.rotation;
            if (q.x * prev.x + q.y * prev.y + q.z * prev.z + q.w * prev.w < 0) q = -q;
            prev = q;
            R.keys[fr][j] = t;
            R.keys[fr][j].rotation = q;
            ra.tracks[j].translations.push_back({(float)fr, t.translation});
            ra.tracks[j].rotations.push_back({(float)fr, q});
            ra.tracks[j].scales.push_back({(float)fr, t.scale});
        }
    }
    if (!ra.Validate()) die("ozz", "RawAnimation invalid");
    R.animation = oa::offline::AnimationBuilder()(ra);
    if (!R.animation) die("ozz", "AnimationBuilder failed");
    R.models.resize(nj);
    R.skin_mats.resize(nj);
    R.inv_bind.resize(nj);
    for (int j = 0; j < nj; j++) R.inv_bind[j] = to_ozz(inverse(R.W[0][R.node_of[j]]));
}

static Group &group_for(Rig &R, int k)
{
    for (Group &g : R.groups)
        if (g.k == k) return g;
    R.groups.emplace_back();
    R.groups.back().k = k;
    return R.groups.back();
}

// The ozz side of the mesh from niff's compiled envelope: bind-space vertices = niff's output
// at frame 0; weights from the file (percent / 100).
static void mesh_from_envelope(Rig &R, const niff_file *f,
                               const std::vector<std::vector<float>> *synthetic_w)
{
    niff_error err;
    niff_pose_set_time(R.pose, 0.0f);
    niff_pose_update(R.pose);
    niff_envelope_evaluate(R.env, R.pose->world, R.out);
    const niff_envelope *e = &f->envelope_list.envelope[R.env->envelope_index];
    (void)err;
    std::vector<char> is_used(R.skeleton->num_joints(), 0);
    for (uint32_t pi = 0; pi < R.env->part_num; pi++) {
        const niff_eval_part *pt = &R.env->part[pi];
        if (pt->kind == NIFF_TAG_MORPH_PART) die("mesh", "a MorphPart (ozz has no morph skinning)");
        int k = (int)pt->node_num;
        Group &g = group_for(R, k);
        if (pt->kind == NIFF_TAG_WEIGHTED_PART) {
            R.weighted_parts++;
            if (pt->flags & NIFF_EVAL_PART_ONE_COPY) R.one_copy_parts++;
        }
        for (uint32_t v = 0; v < pt->vtx_num; v++) {
            uint32_t nv = pt->nv_num ? std::min(v, pt->nv_num - 1) : 0;
            g.pos.insert(g.pos.end(), {R.out[pt->x + v], R.out[pt->y + v], R.out[pt->z + v]});
            if (pt->nv_num)
                g.nrm.insert(g.nrm.end(),
                             {R.out[pt->nx + nv], R.out[pt->ny + nv], R.out[pt->nz + nv]});
            else
                g.nrm.insert(g.nrm.end(), {0.0f, 0.0f, 1.0f});
            g.nx.push_back(pt->x + v), g.ny.push_back(pt->y + v), g.nz.push_back(pt->z + v);
            for (int a = 0; a < k; a++) {
                int j = R.joint_of[pt->node[a]];
                g.idx.push_back((uint16_t)j);
                is_used[j] = 1;
                if (a == k - 1) break;
                float w;
                if (synthetic_w)
                    w = (*synthetic_w)[pi][(size_t)v * k + a];
                else {
                    const niff_weighted_part *wp = &e->weighted_part[pt->index];
                    w = f->weight_list.weight_group[wp->weight_group_index[a]].weight[v] / 100.0f;
                }
                g.w.push_back(w);
            }
        }
        R.vertices += pt->vtx_num;
    }
    for (size_t j = 0; j < is_used.size(); j++)
        if (is_used[j]) R.used.push_back((uint16_t)j);
    for (Group &g : R.groups) {
        size_t n = g.pos.size() / 3;
        g.opos.resize(3 * n), g.onrm.resize(3 * n);
        if (g.w.empty()) g.w.push_back(0);
        ozz::geometry::SkinningJob &job = g.job;
        job.vertex_count = (int)n;
        job.influences_count = g.k;
        job.joint_matrices = ozz::make_span(R.skin_mats);
        job.joint_indices = ozz::make_span(g.idx);
        job.joint_indices_stride = sizeof(uint16_t) * g.k;
        if (g.k > 1) {
            job.joint_weights = ozz::make_span(g.w);
            job.joint_weights_stride = sizeof(float) * (g.k - 1);
        }
        job.in_positions = ozz::make_span(g.pos);
        job.in_positions_stride = 12;
        job.in_normals = ozz::make_span(g.nrm);
        job.in_normals_stride = 12;
        job.out_positions = ozz::make_span(g.opos);
        job.out_positions_stride = 12;
        job.out_normals = ozz::make_span(g.onrm);
        job.out_normals_stride = 12;
        if (!job.Validate()) die("ozz", "SkinningJob invalid");
    }
}

// A synthetic skin of about n vertices around the bones (node -> child, both below a root's
// child) at frame 0: each bone gets vertices in proportion to its length on a cylinder around it
// (radius 0.15 x its length), normals pointing out. k = 1: bound to the bone's upper node; k = 2:
// the upper and lower node, blended by a smoothstep along the bone; k = 4: those two, the upper
// node's parent and a fourth nearby node, weights 1 / (distance^2 + e) normalised. Parts of at
// most 256 vertices share their nodes. niff gets FullWeightedParts (k = 1) or WeightedParts whose
// per-node copies are the vertex in each node's space at frame 0 (the bind pose).
static std::vector<std::vector<float>> make_skin(Rig &R, int n, int k)
{
    niff_error err;
    memset(&err, 0, sizeof err);
    const niff_pose *p = R.pose;
    uint32_t nn = p->node_num;
    if (niff_node_num(R.file) != R.file->obj_list.obj_num)
        die("skin", "the file has nodes other than Objs");
    const std::vector<M34> &W0 = R.W[0];
    struct Bone {
        uint32_t up, low;
        double len;
    };
    std::vector<Bone> bones;
    double total = 0;
    for (uint32_t i = 0; i < nn; i++) {
        uint32_t up = p->parent[i];
        if (up == NIFF_NONE || p->parent[up] == NIFF_NONE) continue;
        double d[3], l = 0;
        for (int c = 0; c < 3; c++) d[c] = W0[i].m[c][3] - W0[up].m[c][3], l += d[c] * d[c];
        l = sqrt(l);
        if (l <= 0) continue;
        bones.push_back({up, i, l});
        total += l;
    }
    niff_file *f = niff_new(NIFF_BUILD_VERSION(NIFF_VERSION_2_0), &err);
    if (!f) die("skin", err.message);
    uint32_t name = niff_add_name(f, "n", &err);
    for (uint32_t i = 0; i < nn; i++)
        if (niff_add_obj(f, name, NIFF_NONE, NULL, &err) == NIFF_NONE) die("skin", err.message);
    uint32_t env = niff_add_envelope(f, name, &err);
    if (env == NIFF_NONE) die("skin", err.message);
    std::vector<std::vector<float>> weights; // per part, k a vertex
    unsigned lcg = 12345u;
    auto rnd = [&]() {
        return (lcg = lcg * 1664525u + 1013904223u, (double)(lcg >> 8) / 16777216.0);
    };
    for (const Bone &b : bones) {
        int count = std::max(1, (int)lround(n * b.len / total));
        uint32_t nodes[4] = {b.up, b.low, NIFF_NONE, NIFF_NONE};
        if (k == 4) {
            nodes[2] = p->parent[b.up];
            for (uint32_t c = 0; c < nn && nodes[3] == NIFF_NONE; c++) // a child of low, else of up
                if (p->parent[c] == b.low) nodes[3] = c;
            for (uint32_t c = 0; c < nn && nodes[3] == NIFF_NONE; c++)
                if (p->parent[c] == b.up && c != b.low) nodes[3] = c;
            for (uint32_t c = 0; c < nn && nodes[3] == NIFF_NONE; c++)
                if (c != nodes[0] && c != nodes[1] && c != nodes[2]) nodes[3] = c;
        }
        double o0[3], d[3], e1[3], e2[3];
        for (int c = 0; c < 3; c++)
            o0[c] = W0[b.up].m[c][3], d[c] = (W0[b.low].m[c][3] - o0[c]) / b.len;
        double h[3] = {1, 0, 0};
        if (fabs(d[0]) > 0.9) h[0] = 0, h[1] = 1;
        e1[0] = d[1] * h[2] - d[2] * h[1], e1[1] = d[2] * h[0] - d[0] * h[2],
        e1[2] = d[0] * h[1] - d[1] * h[0];
        double l1 = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        for (double &c : e1) c /= l1;
        e2[0] = d[1] * e1[2] - d[2] * e1[1], e2[1] = d[2] * e1[0] - d[0] * e1[2],
        e2[2] = d[0] * e1[1] - d[1] * e1[0];
        for (int start = 0; start < count; start += 256) {
            int c = std::min(256, count - start);
            std::vector<double> P(3 * c), N(3 * c), w((size_t)c * k);
            for (int v = 0; v < c; v++) {
                double u = rnd(), th = 6.283185307179586 * rnd(), r = 0.15 * b.len;
                for (int a = 0; a < 3; a++) {
                    N[3 * v + a] = cos(th) * e1[a] + sin(th) * e2[a];
                    P[3 * v + a] = o0[a] + u * b.len * d[a] + r * N[3 * v + a];
                }
                if (k == 1) w[v] = 1;
                if (k == 2) {
                    double s = u * u * (3 - 2 * u);
                    w[2 * v] = 1 - s, w[2 * v + 1] = s;
                }
                if (k == 4) {
                    double sum = 0;
                    for (int a = 0; a < 4; a++) {
                        double dd = 0;
                        for (int q = 0; q < 3; q++)
                            dd += pow(P[3 * v + q] - W0[nodes[a]].m[q][3], 2);
                        sum += (w[4 * v + a] = 1.0 / (dd + 0.01 * b.len * b.len));
                    }
                    for (int a = 0; a < 4; a++) w[4 * v + a] /= sum;
                }
            }
            std::vector<niff_weighted_node> wn(k);
            for (int a = 0; a < k; a++) {
                M34 inv = inverse(W0[nodes[a]]);
                std::vector<niff_vtx> vv(c);
                std::vector<niff_vector> vn(c);
                std::vector<float> vw(c);
                for (int v = 0; v < c; v++) {
                    double q[3], m[3];
                    for (int r = 0; r < 3; r++) {
                        q[r] = inv.m[r][3], m[r] = 0;
                        for (int s = 0; s < 3; s++) {
                            q[r] += inv.m[r][s] * P[3 * v + s];
                            m[r] += W0[nodes[a]].m[s][r] *
                                    N[3 * v + s]; // transpose: back through the normal matrix
                        }
                    }
                    double ml = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                    memset(&vv[v], 0, sizeof vv[v]);
                    memset(&vn[v], 0, sizeof vn[v]);
                    vv[v].x_coordinate = (float)q[0], vv[v].y_coordinate = (float)q[1],
                    vv[v].z_coordinate = (float)q[2];
                    vn[v].x_vector = (float)(m[0] / ml), vn[v].y_vector = (float)(m[1] / ml),
                    vn[v].z_vector = (float)(m[2] / ml);
                    vw[v] = (float)(100.0 * w[(size_t)v * k + a]);
                }
                uint32_t g = niff_add_vtx_group(f, name, vv.data(), c, &err);
                uint32_t gn = niff_add_vtx_nv_group(f, vn.data(), c, &err);
                if (g == NIFF_NONE || gn == NIFF_NONE) die("skin", err.message);
                if (k == 1) {
                    niff_groups gr = {g, gn, NIFF_NONE, NIFF_NONE, NIFF_NONE, NIFF_NONE};
                    if (niff_add_full_weighted_part(f, env, name, NIFF_TAG_OBJ_LIST, nodes[0], &gr,
                                                    &err) == NIFF_NONE)
                        die("skin", err.message);
                } else {
                    uint32_t gw = niff_add_weight_group(f, name, vw.data(), c, &err);
                    if (gw == NIFF_NONE) die("skin", err.message);
                    wn[a] = niff_weighted_node{NIFF_TAG_OBJ_LIST, nodes[a],  gw,       g, gn,
                                               NIFF_NONE,         NIFF_NONE, NIFF_NONE};
                }
            }
            if (k > 1 &&
                niff_add_weighted_part(f, env, name, NIFF_NONE, wn.data(), k, &err) == NIFF_NONE)
                die("skin", err.message);
            std::vector<float> fw(w.begin(), w.end());
            weights.push_back(fw);
        }
    }
    R.skin_file = f;
    R.env = niff_envelope_compile(f, env, NULL, &err);
    if (!R.env) die("compile", err.message);
    return weights;
}

// ---------------------------------------------------------------------------------------- frames
struct Ozz {
    Rig *R;
    oa::SamplingJob::Context ctx;
    std::vector<om::SoaTransform> locals;
    explicit Ozz(Rig &r)
        : R(&r), ctx(r.animation->num_tracks()), locals(r.skeleton->num_soa_joints())
    {
    }
    void sample(float frame)
    {
        oa::SamplingJob s;
        s.animation = R->animation.get();
        s.context = &ctx;
        s.ratio = frame / R->animation->duration();
        s.output = ozz::make_span(locals);
        if (!s.Run()) die("ozz", "SamplingJob failed");
    }
    // The raw keys of a whole frame as ozz's local transforms, without the runtime's key
    // compression (16-bit quaternions, half-float translations and scales).
    void raw_frame(uint32_t fr)
    {
        const std::vector<om::Transform> &k = R->keys[fr];
        for (size_t s = 0; s < locals.size(); s++) {
            om::Transform t[4];
            for (int i = 0; i < 4; i++)
                t[i] = 4 * s + i < k.size() ? k[4 * s + i] : om::Transform::identity();
#define LANES(f) om::simd_float4::Load(t[0].f, t[1].f, t[2].f, t[3].f)
            locals[s].translation = {LANES(translation.x), LANES(translation.y),
                                     LANES(translation.z)};
            locals[s].rotation = {LANES(rotation.x), LANES(rotation.y), LANES(rotation.z),
                                  LANES(rotation.w)};
            locals[s].scale = {LANES(scale.x), LANES(scale.y), LANES(scale.z)};
#undef LANES
        }
    }
    void hierarchy()
    {
        oa::LocalToModelJob l;
        l.skeleton = R->skeleton.get();
        l.input = ozz::make_span(locals);
        l.output = ozz::make_span(R->models);
        if (!l.Run()) die("ozz", "LocalToModelJob failed");
    }
    void skin()
    {
        for (uint16_t j : R->used) R->skin_mats[j] = R->models[j] * R->inv_bind[j];
        for (Group &g : R->groups)
            if (!g.job.Run()) die("ozz", "SkinningJob failed");
    }
};

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: frame FILE.niff [--skin N K] [SECONDS]\n");
        return 2;
    }
    int skin_n = 0, skin_k = 0, a = 2;
    if (argc > 4 && strcmp(argv[2], "--skin") == 0)
        skin_n = atoi(argv[3]), skin_k = atoi(argv[4]), a = 5;
    double seconds = argc > a ? atof(argv[a]) : 0.3;
    niff_error err;
    Rig R;
    R.file = niff_read_file(argv[1], NULL, &err);
    if (!R.file) die(argv[1], err.message);
    R.pose = niff_pose_create(R.file, NULL, &err);
    if (!R.pose) die("pose", err.message);
    R.end = clip_end(R.file);
    bake(R);
    std::vector<std::vector<float>> sw;
    if (skin_n) {
        sw = make_skin(R, skin_n, skin_k);
    } else {
        R.env = niff_envelope_compile(R.file, 0, NULL, &err);
        if (!R.env) die("compile", err.message);
    }
    R.out = (float *)aligned_alloc(64, (niff_envelope_output_floats(R.env) * 4 + 63) / 64 * 64);
    mesh_from_envelope(R, skin_n ? R.skin_file : R.file, skin_n ? &sw : nullptr);
    Ozz O(R);
    niff_pose *p = R.pose;

    // ---- the checks at every whole frame: the baked keys through ozz's hierarchy (the
    // conversion: must agree within 1e-4), ozz's sampled (compressed) keys through it, and the
    // same halfway between frames (where the two interpolate differently)
    double dmax[3] = {0, 0, 0}; // raw keys, sampled at whole frames, sampled between frames
    for (int pass = 0; pass < 3; pass++)
        for (uint32_t fr = 0; fr + (pass == 2) <= R.end; fr++) {
            float t = (float)fr + (pass == 2 ? 0.5f : 0.0f);
            if (pass == 0)
                O.raw_frame(fr);
            else
                O.sample(t);
            O.hierarchy();
            niff_pose_set_time(p, t);
            niff_pose_update(p);
            for (size_t j = 0; j < R.node_of.size(); j++) {
                float m[4][4];
                ozz_get(R.models[j], m);
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 4; c++) {
                        double x = p->world[R.node_of[j]].m[r][c];
                        dmax[pass] =
                            std::max(dmax[pass], fabs(m[c][r] - x) / std::max(1.0, fabs(x)));
                    }
            }
        }
    // skin positions at one time between frames
    float tcheck = R.end > 0 ? 0.37f * R.end : 0.0f;
    O.sample(tcheck), O.hierarchy(), O.skin();
    niff_pose_set_time(p, tcheck), niff_pose_update(p),
        niff_envelope_evaluate(R.env, p->world, R.out);
    O.sample((float)(R.end / 2)), O.hierarchy(), O.skin();
    niff_pose_set_time(p, (float)(R.end / 2)), niff_pose_update(p),
        niff_envelope_evaluate(R.env, p->world, R.out);
    double extent = 0;
    std::string sd;
    for (Group &g : R.groups) {
        double sdiff = 0;
        for (size_t v = 0; v < g.nx.size(); v++) {
            sdiff = std::max({sdiff, (double)fabsf(R.out[g.nx[v]] - g.opos[3 * v]),
                              (double)fabsf(R.out[g.ny[v]] - g.opos[3 * v + 1]),
                              (double)fabsf(R.out[g.nz[v]] - g.opos[3 * v + 2])});
            for (int c = 0; c < 3; c++) extent = std::max(extent, (double)fabsf(g.opos[3 * v + c]));
        }
        char b[64];
        snprintf(b, sizeof b, "%s%.1e@k%d", sd.empty() ? "" : ",", sdiff, g.k);
        sd += b;
    }
    std::string det;
    for (uint32_t i : R.detached)
        det += (det.empty() ? " detached=" : ",") + std::string(niff_node_name(R.file, i));

    // ---- timing: the time moves forward by 0.37 frames a call and wraps at the end
    const float step = 0.37f, span = R.end > 0 ? (float)R.end : 1.0f;
    float to = 0, tn = 0;
    auto adv = [&](float &t) {
        t += step;
        if (t > span) t -= span;
        return t;
    };
#define LOOP(body)                         \
    Meter([&](long calls) {                \
        for (long i = 0; i < calls; i++) { \
            body;                          \
        }                                  \
    })
    // clang-format off
    std::vector<Meter> ms = {
        LOOP(O.sample(adv(to))), // ozz: sampling, hierarchy, skinning, the whole frame
        LOOP(O.hierarchy()),
        LOOP(O.skin()),
        LOOP(O.sample(adv(to)); O.hierarchy(); O.skin()),
        LOOP(niff_pose_set_time(p, adv(tn))), // niff: the same
        LOOP(niff_pose_update(p)),
        LOOP(niff_envelope_evaluate(R.env, p->world, R.out)),
        LOOP(niff_pose_set_time(p, adv(tn)); niff_pose_update(p);
             niff_envelope_evaluate(R.env, p->world, R.out)),
    };
    // clang-format on
#undef LOOP
    std::vector<double> m = measure(ms, seconds);
    sink = R.out[0];
    const char *name = strrchr(argv[1], '/') ? strrchr(argv[1], '/') + 1 : argv[1];
    std::string ks;
    for (Group &g : R.groups)
        ks += (ks.empty() ? "" : "+") + std::to_string(g.nx.size()) + "@k" + std::to_string(g.k);
    printf("rig=%s%s nodes=%u frames=%u verts=%zu (%s) one_copy=%d/%d | ozz_sample=%.3f "
           "ozz_hier=%.3f ozz_skin=%.3f ozz_frame=%.3f"
           " | niff_set_time=%.3f niff_update=%.3f niff_evaluate=%.3f niff_frame=%.3f | "
           "niff/ozz=%.2f | world_diff=%.1e"
           " ozz_sampled=%.1e half_frame=%.1e skin_diff=%s (extent %.3g)%s%s\n",
           name, skin_n ? (" skin" + std::to_string(skin_k)).c_str() : "", p->node_num, R.end + 1,
           R.vertices, ks.c_str(), R.one_copy_parts, R.weighted_parts, m[0], m[1], m[2], m[3], m[4],
           m[5], m[6], m[7], m[3] / m[7], dmax[0], dmax[1], dmax[2], sd.c_str(), extent,
           det.c_str(), dmax[0] <= 1e-4 ? "" : " WORLD CHECK FAILED");
    free(R.out);
    niff_envelope_free(R.env);
    niff_pose_free(R.pose);
    niff_free(R.file);
    niff_free(R.skin_file);
    return dmax[0] <= 1e-4 ? 0 : 3;
}

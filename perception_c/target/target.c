/* target.c — the pointed segment, P_raw, P_extended and the hit point
 * (thesis Figures 18 and 30 with erratum E7). */
#include "perception_c/target/target.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "perception_c/target/arm_depth.h"
#include "perception_c/common/status.h"

struct target_finder {
    int w, h;
    arm_depth *arm;            /* the arm_depth ray's fitter */
    target_point *raw, *ext;   /* w*h each */
    int32_t *valid_count;      /* w*h+1: valid-depth pixels per label */
    uint8_t *region;           /* w*h: 1 on the object (object_step_frac) */
    uint8_t *ext_object;       /* w*h: per P_extended point, bit 0 on the object,
                                  bit 1 in the segment's box */
    int32_t *queue;            /* w*h: the growth's pixels, in order */
    int32_t *split;            /* w*h: the labels with a segment joined to the person cut
                                  down to its part off the body (split_from_body) */
    float *reach_m;            /* w*h+1: per label, its farthest valid pixel from the hit
                                  (object_piece_scale) */
};

target_finder *target_create(int width, int height)
{
    if (width < 1 || height < 1) return NULL;
    target_finder *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    size_t n = (size_t)width * height;
    t->w = width;
    t->h = height;
    t->raw = malloc(n * sizeof *t->raw);
    t->ext = malloc(n * sizeof *t->ext);
    t->valid_count = malloc((n + 1) * sizeof *t->valid_count);
    t->region = malloc(n);
    t->ext_object = malloc(n);
    t->queue = malloc(n * sizeof *t->queue);
    t->split = malloc(n * sizeof *t->split);
    t->reach_m = malloc((n + 1) * sizeof *t->reach_m);
    t->arm = arm_depth_create(width, height);
    if (!t->raw || !t->ext || !t->valid_count || !t->region || !t->ext_object || !t->queue || !t->split || !t->reach_m || !t->arm) {
        target_destroy(t);
        return NULL;
    }
    return t;
}

void target_destroy(target_finder *t)
{
    if (!t) return;
    free(t->raw);
    free(t->ext);
    free(t->valid_count);
    free(t->region);
    free(t->ext_object);
    free(t->queue);
    free(t->split);
    free(t->reach_m);
    arm_depth_destroy(t->arm);
    free(t);
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The joints of the pointing (left) arm and hand. */
static int is_pointing_arm_joint(int j)
{
    return j == SKEL_SHOULDER_LEFT || j == SKEL_ELBOW_LEFT || j == SKEL_WRIST_LEFT ||
           j == SKEL_HAND_LEFT || j == SKEL_HAND_TIP_LEFT || j == SKEL_THUMB_LEFT;
}

/* The body model of b; with free_arm, without the pointing arm's spheres
 * and capsules (those whose joints are all the left arm's). */
static int inside_body_model(const skel_body *b, const target_params *p, const double q[3], int free_arm)
{
    static const int hands[] = { SKEL_HAND_LEFT, SKEL_HAND_TIP_LEFT, SKEL_THUMB_LEFT,
                                 SKEL_HAND_RIGHT, SKEL_HAND_TIP_RIGHT, SKEL_THUMB_RIGHT };
    const double hr2 = p->hand_radius_m * p->hand_radius_m;
    const double br2 = p->body_radius_m * p->body_radius_m;
    for (size_t i = 0; i < sizeof hands / sizeof hands[0]; i++) {
        if (free_arm && is_pointing_arm_joint(hands[i])) continue;
        const skel_joint *j = &b->joints[hands[i]];
        if (j->tracking == SKEL_NOT_TRACKED) continue;
        double d[3] = { q[0] - j->cam[0], q[1] - j->cam[1], q[2] - j->cam[2] };
        if (dot3(d, d) <= hr2) return 1;
    }
    for (int i = 0; i < SKEL_BONES; i++) {
        if (free_arm && is_pointing_arm_joint(skel_bones[i][0]) && is_pointing_arm_joint(skel_bones[i][1]))
            continue;
        const skel_joint *a = &b->joints[skel_bones[i][0]], *c = &b->joints[skel_bones[i][1]];
        if (a->tracking == SKEL_NOT_TRACKED || c->tracking == SKEL_NOT_TRACKED) continue;
        if (skel_seg_dist2(q, a->cam, c->cam) <= br2) return 1;
    }
    return 0;
}

int target_inside_body(const skel_body *b, const target_params *p, const double q[3])
{
    return inside_body_model(b, p, q, 0);
}

/* The body model as the ray's search applies it. With the arm_depth ray
 * the arm's own points end at the ray's origin (their hand end: the
 * measured fingertip), so a point more than tip_free_past_m beyond it
 * along the ray is not the pointing arm, whatever the noisy joints' 9 cm
 * capsules and 7 cm hand spheres say: only the rest of the body excludes
 * it. The object a finger nearly touches lies there. */
typedef struct {
    const skel_body     *b;
    const target_params *p;
    int                  free_past;  /* 1: the measured arm end frees what lies beyond */
    const double        *o, *d;      /* the ray: origin (the arm's end), unit direction */
} body_model;

static int body_has(const body_model *m, const double q[3])
{
    int free_arm = 0;
    if (m->free_past) {
        double v[3] = { q[0] - m->o[0], q[1] - m->o[1], q[2] - m->o[2] };
        free_arm = dot3(v, m->d) > m->p->tip_free_past_m;
    }
    return inside_body_model(m->b, m->p, q, free_arm);
}

/* Counts valid-depth pixels per label; returns the total. Labels outside
 * [0, w*h] count as segment 0. */
static long count_segments(target_finder *t, const frame *f, const int32_t *labels)
{
    const size_t n = (size_t)t->w * t->h;
    memset(t->valid_count, 0, (n + 1) * sizeof *t->valid_count);
    long total = 0;
    for (size_t i = 0; i < n; i++) {
        if (f->depth_mm[i] <= 0) continue;
        int32_t l = labels[i];
        if (l < 0 || (size_t)l > n) l = 0;
        t->valid_count[l]++;
        total++;
    }
    return total;
}

static int is_support(const target_finder *t, int32_t label, long total, const target_params *p)
{
    return (double)t->valid_count[label] > p->support_fraction * (double)total;
}

#define TARGET_MAX_REJECT 4
/* select = angle ranks a candidate outside the select cone by this plus its
 * squared tangent: after every candidate inside (their key, a squared
 * distance in m^2 within ray_radius_m of a ray in a frame of at most a few
 * metres, is far below it). */
#define SELECT_OUTSIDE 1e6

static int rejected(const int32_t *reject, int n, int32_t l)
{
    for (int k = 0; k < n; k++)
        if (reject[k] == l) return 1;
    return 0;
}

static int is_hand_joint(int j)
{
    return j == SKEL_HAND_LEFT || j == SKEL_HAND_TIP_LEFT || j == SKEL_THUMB_LEFT ||
           j == SKEL_HAND_RIGHT || j == SKEL_HAND_TIP_RIGHT || j == SKEL_THUMB_RIGHT;
}

/* Whether q lies in a capsule of a bone away from the hands (forearm,
 * upper arm, trunk, legs): an object the hand touches never does, an arm
 * does. */
static int inside_far_body(const skel_body *b, const target_params *p, const double q[3])
{
    const double br2 = p->body_radius_m * p->body_radius_m;
    for (int i = 0; i < SKEL_BONES; i++) {
        if (is_hand_joint(skel_bones[i][0]) || is_hand_joint(skel_bones[i][1])) continue;
        const skel_joint *a = &b->joints[skel_bones[i][0]], *c = &b->joints[skel_bones[i][1]];
        if (a->tracking == SKEL_NOT_TRACKED || c->tracking == SKEL_NOT_TRACKED) continue;
        if (skel_seg_dist2(q, a->cam, c->cam) <= br2) return 1;
    }
    return 0;
}

/* Share of segment seg's valid pixels inside the body's capsules away from
 * the hands. */
static double body_fraction(const target_finder *t, const frame *f, const int32_t *labels,
                            int32_t seg, const skel_body *b, const target_params *p)
{
    long in = 0, all = 0;
    const size_t n = (size_t)t->w * t->h;
    for (size_t i = 0; i < n; i++) {
        if (labels[i] != seg || f->depth_mm[i] <= 0) continue;
        double q[3];
        frame_backproject(f, (double)(i % t->w), (double)(i / t->w), f->depth_mm[i], q);
        all++;
        in += inside_far_body(b, p, q);
    }
    return all ? (double)in / (double)all : 0;
}

/* The offset over which the crease test's normals are taken: wide enough
 * to average the sensor's depth steps, narrow enough to stay on one face. */
#define CREASE_NORMAL_PX 3

static void backproject_f(const frame *f, int x, int y, double q[3])
{
    frame_backproject(f, x, y, f->depth_mm[(size_t)y * f->width + x], q);
}

/* The surface normal at (x, y), from the points CREASE_NORMAL_PX away in
 * x and y, turned toward the camera; 0 when a point has no depth. */
static int grid_normal(const frame *f, int x, int y, double n[3])
{
    const int k = CREASE_NORMAL_PX, w = f->width, h = f->height;
    if (x < k || y < k || x + k >= w || y + k >= h) return 0;
    const float *d = f->depth_mm;
    if (d[(size_t)y * w + x - k] <= 0 || d[(size_t)y * w + x + k] <= 0 ||
        d[(size_t)(y - k) * w + x] <= 0 || d[(size_t)(y + k) * w + x] <= 0)
        return 0;
    double a[3], b[3], c[3], e[3];
    backproject_f(f, x - k, y, a);
    backproject_f(f, x + k, y, b);
    backproject_f(f, x, y - k, c);
    backproject_f(f, x, y + k, e);
    double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] }, v[3] = { e[0] - c[0], e[1] - c[1], e[2] - c[2] };
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    double l = sqrt(dot3(n, n));
    if (!(l > 0)) return 0;
    double s = (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) > 0 ? -1.0 / l : 1.0 / l;
    for (int i = 0; i < 3; i++) n[i] *= s;
    return 1;
}

/* Whether the step from pixel (xi, yi) to (xj, yj) folds inward: with
 * outward normals, across a concave crease they turn toward each other,
 * (n_i - n_j) . (p_j - p_i) > 0; sharper than the sine given parts. */
static int concave_step(const frame *f, int xi, int yi, int xj, int yj, double sin_crease)
{
    double ni[3], nj[3], pi[3], pj[3];
    if (!grid_normal(f, xi, yi, ni) || !grid_normal(f, xj, yj, nj)) return 0;
    backproject_f(f, xi, yi, pi);
    backproject_f(f, xj, yj, pj);
    double d[3] = { pj[0] - pi[0], pj[1] - pi[1], pj[2] - pi[2] };
    double l = sqrt(dot3(d, d));
    if (!(l > 0)) return 0;
    double c = ((ni[0] - nj[0]) * d[0] + (ni[1] - nj[1]) * d[1] + (ni[2] - nj[2]) * d[2]) / l;
    return c > sin_crease;
}

/* The object: the segment's valid pixels grown through 8-neighbours (and
 * the pixel beyond a missing one) of continuous depth, off the support,
 * within max_m of the hit; FH boundaries crossed only where the surface
 * does not fold inward. With piece_reach (per label, its farthest pixel
 * from the hit), a pixel of an FH segment that reaches farther than max_m
 * is not entered: the growth takes whole segments. Marks t->region and
 * widens box (x0 y0 x1 y1, the segment's) to it; the pixels of the seed
 * and the region in n_seed, n_region; returns the steps refused for the
 * bound (> 0: the growth leaked). */
static long grow_object(target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                        int32_t seg, const double hit[3], const target_params *p, const body_model *body,
                        double max_m, const float *piece_reach, int box[4], long *n_seed, long *n_region)
{
    const size_t n_px = (size_t)t->w * t->h;
    static const int dx[8] = { 1, -1, 0, 0, 1, 1, -1, -1 }, dy[8] = { 0, 0, 1, -1, 1, -1, 1, -1 };
    const int w = t->w, h = t->h;
    const float *d = f->depth_mm;
    const double max2 = max_m * max_m;
    const double sin_crease = sin(p->object_crease_deg * M_PI / 180.0);
    memset(t->region, 0, (size_t)w * h);
    long head = 0, tail = 0, bounded = 0;
    for (size_t i = 0; i < (size_t)w * h; i++)
        if (labels[i] == seg && d[i] > 0 && !(support && support[i])) {
            t->region[i] = 1;
            t->queue[tail++] = (int32_t)i;
        }
    *n_seed = tail;
    while (head < tail) {
        const int32_t i = t->queue[head++];
        const int x = i % w, y = i / w;
        const double zi = d[i];
        for (int k = 0; k < 8; k++) {
            for (int s = 1; s <= 2; s++) {
                const int xj = x + s * dx[k], yj = y + s * dy[k];
                if (xj < 0 || yj < 0 || xj >= w || yj >= h) break;
                const size_t j = (size_t)yj * w + xj;
                if (d[j] <= 0) continue;   /* a missing pixel: try the one beyond */
                if (t->region[j] || (support && support[j])) break;
                if (fabs(d[j] - zi) > p->object_step_frac * zi * s) break;
                if (piece_reach && labels[j] > 0 && (size_t)labels[j] <= n_px && piece_reach[labels[j]] > max_m)
                    break;   /* a piece that reaches out of the bound: another object */
                double q[3];
                frame_backproject(f, xj, yj, d[j], q);
                double e[3] = { q[0] - hit[0], q[1] - hit[1], q[2] - hit[2] };
                if (dot3(e, e) > max2) { bounded++; break; }
                if (body && body_has(body, q)) break;   /* a segment split off the person */
                if (labels[j] != labels[i] && labels[j] > 0 && labels[i] > 0 &&
                    concave_step(f, x, y, xj, yj, sin_crease))
                    break;
                t->region[j] = 1;
                t->queue[tail++] = (int32_t)j;
                if (xj < box[0]) box[0] = xj;
                if (xj > box[2]) box[2] = xj;
                if (yj < box[1]) box[1] = yj;
                if (yj > box[3]) box[3] = yj;
                break;
            }
        }
    }
    *n_region = tail;
    return bounded;
}

/* A growth that reaches object_max_m from the hit has run into what the
 * object stands in or on (a desk the support planes missed, a bin of
 * clutter: the objects of MANIFEST.md are all smaller); it is retried
 * within half the radius, this many times in all, and then the object is
 * the segment's pieces (object_piece_scale, object_pieces) or the segment
 * alone. */
#define OBJECT_TRIES 3

/* Per label of labels, the distance of its farthest valid, non-support
 * pixel from hit into t->reach_m (0 for a label without one). */
static void label_reach(target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                        const double hit[3])
{
    const size_t n = (size_t)t->w * t->h;
    memset(t->reach_m, 0, (n + 1) * sizeof *t->reach_m);
    for (size_t i = 0; i < n; i++) {
        const int32_t l = labels[i];
        if (l <= 0 || (size_t)l > n || f->depth_mm[i] <= 0 || (support && support[i])) continue;
        double q[3];
        frame_backproject(f, (double)(i % t->w), (double)(i / t->w), f->depth_mm[i], q);
        double e[3] = { q[0] - hit[0], q[1] - hit[1], q[2] - hit[2] };
        const float r = (float)sqrt(dot3(e, e));
        if (r > t->reach_m[l]) t->reach_m[l] = r;
    }
}

/* Every growth leaked: the object touches what it stands in with no depth
 * step or crease between (a white roll flush with a red pack in a bin).
 * The segment is then taken for a piece of the object, and the object for
 * the FH segments reached from it that lie wholly within
 * object_piece_scale x the segment's own reach from the hit: the pieces
 * around it (its rim, its shaded side, its wrap), not the larger things it
 * touches. Returns whether that growth stayed in its bound (it then marks
 * t->region, box, n_seed and n_region as grow_object does). */
static int object_pieces(target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                         int32_t seg, const double hit[3], const target_params *p, const body_model *body,
                         int box[4], long *n_seed, long *n_region)
{
    label_reach(t, f, labels, support, hit);
    const double max_m = p->object_piece_scale * t->reach_m[seg];
    if (!(max_m > 0)) return 0;
    return grow_object(t, f, labels, support, seg, hit, p, body, max_m, t->reach_m, box, n_seed, n_region) == 0;
}

/* Fills segment, bbox, P_raw, P_extended (with the object) and the
 * robot-frame hit. body: the person, whom the growth must not enter (a
 * segment that was split off them), or NULL. */
static void fill_result(target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                        int32_t seg, const target_params *p, const body_model *body, target_result *r)
{
    const int w = t->w, h = t->h;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    size_t nr = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * w + x;
            if (labels[i] != seg) continue;
            if (x < x0) x0 = x;
            if (x > x1) x1 = x;
            if (y < y0) y0 = y;
            if (y > y1) y1 = y;
            if (f->depth_mm[i] > 0) {
                double q[3];
                frame_backproject(f, x, y, f->depth_mm[i], q);
                target_point *tp = &t->raw[nr++];
                tp->xyz[0] = (float)q[0];
                tp->xyz[1] = (float)q[1];
                tp->xyz[2] = (float)q[2];
                tp->u = x;
                tp->v = y;
            }
        }
    int box[4] = { x0, y0, x1, y1 };
    const int grow = p->object_step_frac > 0;
    int free_box = 1;
    if (grow) {
        int b[4];
        double max_m = p->object_max_m;
        int k = 0;
        long n_seg = 0, n_reg = 0;
        for (; k < OBJECT_TRIES; k++, max_m *= 0.5) {
            memcpy(b, box, sizeof b);
            if (grow_object(t, f, labels, support, seg, r->hit_cam, p, body, max_m, NULL, b, &n_seg, &n_reg) == 0)
                break;
        }
        int pieces = 0;
        if (k == OBJECT_TRIES && p->object_piece_scale > 0) {
            memcpy(b, box, sizeof b);
            pieces = object_pieces(t, f, labels, support, seg, r->hit_cam, p, body, b, &n_seg, &n_reg);
        }
        if ((k < OBJECT_TRIES || pieces) && (double)n_reg >= p->object_min_grow * (double)n_seg) {
            memcpy(box, b, sizeof b);
            if (pieces) free_box = 0;   /* it leaked: off the pieces, the box may hold clutter */
        } else {   /* still leaking at the smallest bound, or the segment was whole */
            for (size_t i = 0; i < (size_t)w * h; i++)
                t->region[i] = labels[i] == seg && f->depth_mm[i] > 0 && !(support && support[i]);
            if (k == OBJECT_TRIES) {
                k = -1;
                free_box = 0;
            }
        }
        r->object_tries = k;
    }
    size_t ne = 0, no = 0;
    for (int y = box[1]; y <= box[3]; y++)
        for (int x = box[0]; x <= box[2]; x++) {
            size_t i = (size_t)y * w + x;
            if (f->depth_mm[i] <= 0) continue;
            double q[3];
            frame_backproject(f, x, y, f->depth_mm[i], q);
            if (grow) {
                no += t->region[i];
                const int in_seg_box = free_box && x >= x0 && x <= x1 && y >= y0 && y <= y1;
                const int grown = t->region[i] && labels[i] != seg;
                t->ext_object[ne] = (uint8_t)(t->region[i] | (in_seg_box ? 2 : 0) | (grown ? 4 : 0));
            }
            target_point *tp = &t->ext[ne++];
            tp->xyz[0] = (float)q[0];
            tp->xyz[1] = (float)q[1];
            tp->xyz[2] = (float)q[2];
            tp->u = x;
            tp->v = y;
        }
    r->segment = seg;
    r->bbox[0] = x0;
    r->bbox[1] = y0;
    r->bbox[2] = x1;
    r->bbox[3] = y1;
    memcpy(r->object_bbox, box, sizeof r->object_bbox);
    r->p_raw = t->raw;
    r->n_raw = nr;
    r->p_extended = t->ext;
    r->n_extended = ne;
    r->object = grow ? t->ext_object : NULL;
    r->n_object = no;
    calib_cam_to_robot(&f->T_robot_cam, r->hit_cam, r->hit_robot);
}

static int usable(const skel_joint *j, const target_params *p)
{
    return j->tracking >= p->min_tracking;
}

static const char *joint_name(int j)
{
    switch (j) {
    case SKEL_HEAD: return "Head";
    case SKEL_SHOULDER_LEFT: return "ShoulderLeft";
    case SKEL_HAND_LEFT: return "HandLeft";
    case SKEL_ELBOW_LEFT: return "ElbowLeft";
    case SKEL_WRIST_LEFT: return "WristLeft";
    case SKEL_HAND_TIP_LEFT: return "HandTipLeft";
    default: return "joint";
    }
}

/* The arm line: the weighted least-squares line through ShoulderLeft,
 * ElbowLeft, WristLeft, HandLeft and HandTipLeft (the hand joints count a
 * quarter: Kinect's hand-tip noise is about twice the others'). Its
 * direction is the largest eigenvector of the weighted scatter (power
 * iteration from shoulder->tip, which it is close to: arm_principal_axis),
 * turned toward the tip; its origin is the line's point nearest the tip. A whole arm is a
 * longer, better averaged baseline than the forearm. */
static int arm_ray(const skel_body *b, const target_params *p, double o[3], double d[3])
{
    static const int js[5] = { SKEL_SHOULDER_LEFT, SKEL_ELBOW_LEFT, SKEL_WRIST_LEFT,
                               SKEL_HAND_LEFT, SKEL_HAND_TIP_LEFT };
    static const double wt[5] = { 1, 1, 1, 0.25, 0.25 };
    for (int a = 0; a < 5; a++)
        if (!usable(&b->joints[js[a]], p)) return js[a];
    double c[3] = { 0, 0, 0 }, wsum = 0, C[3][3] = { { 0 } };
    for (int a = 0; a < 5; a++) {
        for (int k = 0; k < 3; k++) c[k] += wt[a] * b->joints[js[a]].cam[k];
        wsum += wt[a];
    }
    for (int k = 0; k < 3; k++) c[k] /= wsum;
    for (int a = 0; a < 5; a++) {
        double e[3];
        for (int k = 0; k < 3; k++) e[k] = b->joints[js[a]].cam[k] - c[k];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) C[i][k] += wt[a] * e[i] * e[k];
    }
    const double *tip = b->joints[SKEL_HAND_TIP_LEFT].cam, *sh = b->joints[SKEL_SHOULDER_LEFT].cam;
    double x[3] = { tip[0] - sh[0], tip[1] - sh[1], tip[2] - sh[2] };
    if (!(sqrt(dot3(x, x)) > 1e-6) || arm_principal_axis(C, x)) return SKEL_HAND_TIP_LEFT;
    double tc[3] = { tip[0] - c[0], tip[1] - c[1], tip[2] - c[2] };
    if (dot3(x, tc) < 0)
        for (int i = 0; i < 3; i++) x[i] = -x[i];
    double s = dot3(tc, x);
    for (int i = 0; i < 3; i++) {
        o[i] = c[i] + s * x[i];
        d[i] = x[i];
    }
    return -1;
}

/* Sets origin and unit direction for a ray kind; returns the joint id that
 * prevents it, or -1 if the ray is defined. */
static int make_ray(const skel_body *b, int kind, const target_params *p, double o[3], double d[3])
{
    if (kind == TARGET_RAY_ARM_FIT) return arm_ray(b, p, o, d);
    const skel_joint *tip = &b->joints[SKEL_HAND_TIP_LEFT];
    const skel_joint *from, *to;
    if (kind == TARGET_RAY_ELBOW_WRIST) {
        from = &b->joints[SKEL_ELBOW_LEFT];
        to = &b->joints[SKEL_WRIST_LEFT];
        if (!usable(from, p)) return SKEL_ELBOW_LEFT;
        if (!usable(to, p)) return SKEL_WRIST_LEFT;
    } else {
        from = &b->joints[SKEL_HEAD];
        to = tip;
        if (!usable(from, p)) return SKEL_HEAD;
    }
    if (!usable(tip, p)) return SKEL_HAND_TIP_LEFT;
    double v[3] = { to->cam[0] - from->cam[0], to->cam[1] - from->cam[1], to->cam[2] - from->cam[2] };
    double l = sqrt(dot3(v, v));
    if (!(l > 1e-6)) return kind == TARGET_RAY_ELBOW_WRIST ? SKEL_WRIST_LEFT : SKEL_HEAD;
    for (int i = 0; i < 3; i++) {
        o[i] = tip->cam[i];
        d[i] = v[i] / l;
    }
    return -1;
}

/* The body whose pointing joints are best tracked; the first on a tie. */
static const skel_body *pointing_body(const skel_frame *s)
{
    const skel_body *b = NULL;
    int best = -1;
    for (int i = 0; i < s->n_bodies; i++) {
        const skel_body *c = &s->bodies[i];
        int score = c->joints[SKEL_HAND_TIP_LEFT].tracking + c->joints[SKEL_WRIST_LEFT].tracking +
                    c->joints[SKEL_ELBOW_LEFT].tracking + c->joints[SKEL_HEAD].tracking;
        if (score > best) {
            best = score;
            b = c;
        }
    }
    return b;
}

/* The ray of body b into r (ray_kind, ray_origin_cam, ray_dir_cam,
 * ray_note, arm_points): the asked-for kind, else the next whose joints
 * are tracked (arm, then forearm, then eye); arm_depth starts from the
 * joints' arm line and refines it on the depth. PNC_OK or PNC_E_NO_ARM. */
static int choose_ray(target_finder *t, const frame *f, const uint8_t *support, const skel_body *b,
                      const target_params *p, target_result *r, char *err, size_t err_len)
{
    double o[3], d[3];
    const int want_depth = p->ray == TARGET_RAY_ARM_DEPTH;
    int kind = want_depth ? TARGET_RAY_ARM_FIT : p->ray;
    int missing = make_ray(b, kind, p, o, d);
    if (missing >= 0) {
        int other = kind == TARGET_RAY_ELBOW_WRIST ? TARGET_RAY_EYE_FINGER : TARGET_RAY_ELBOW_WRIST;
        if (kind == TARGET_RAY_ARM_FIT) {   /* the arm, then the forearm, then the eye */
            missing = make_ray(b, TARGET_RAY_ELBOW_WRIST, p, o, d);
            if (missing < 0) other = TARGET_RAY_ELBOW_WRIST;
            else other = TARGET_RAY_EYE_FINGER;
        }
        int missing2 = make_ray(b, other, p, o, d);
        if (missing2 >= 0) {
            snprintf(err, err_len, "left arm not tracked: %s (and %s for the %s ray)",
                     joint_name(missing), joint_name(missing2),
                     other == TARGET_RAY_EYE_FINGER ? "eye-finger" : "elbow-wrist");
            return PNC_E_NO_ARM;
        }
        snprintf(r->ray_note, sizeof r->ray_note, "%s not tracked: the %s ray", joint_name(missing),
                 other == TARGET_RAY_EYE_FINGER ? "eye-finger" : "elbow-wrist");
        kind = other;
    }
    if (want_depth && kind == TARGET_RAY_ARM_FIT) {
        arm_depth_fit fit;
        char why[128];
        if (arm_depth_fit_ray(t->arm, f, support, b, p, d, &fit, why, sizeof why) == PNC_OK) {
            memcpy(o, fit.origin, sizeof o);
            memcpy(d, fit.dir, sizeof d);
            kind = TARGET_RAY_ARM_DEPTH;
            r->arm_points = fit.points;
        } else {
            snprintf(r->ray_note, sizeof r->ray_note, "%s: the arm joints' line", why);
        }
    }
    r->ray_kind = kind;
    memcpy(r->ray_origin_cam, o, sizeof o);
    memcpy(r->ray_dir_cam, d, sizeof d);
    return PNC_OK;
}

/* What one pass over the frame along the ray finds (pixel indices, -1:
 * none). */
typedef struct {
    long   best_i;          /* the hit: a candidate in a usable segment */
    double best_lambda;
    long   bg_i;            /* the nearest background candidate (segment 0, support) */
    double bg_lambda;
    long   n_background;    /* background candidates */
    long   cone_i;          /* outside the cylinder, the usable point of smallest
                               angle within the miss cone */
    double cone_lambda;
    double snap_a2;         /* the hit came from the miss cone: its tan^2 angle, else -1 */
    long   split_px;        /* > 0: the hit segment was joined to the person; t->split
                               holds it cut down to this many pixels off the body */
} ray_hits;

/* What the passes share: the frame, the ray, the thresholds. */
typedef struct {
    const target_finder *t;
    int32_t             *split;          /* t->split, written by split_from_body */
    uint8_t             *seen;           /* t->region, the same */
    int32_t             *queue;          /* t->queue, the same */
    const frame         *f;
    const int32_t       *labels;
    const uint8_t       *support;
    const skel_body     *b;
    const target_params *p;
    const double        *o, *d;          /* the ray */
    body_model           m;              /* the body model along it */
    long                 total;          /* valid pixels (is_support) */
    double               rr2;            /* ray_radius_m^2 */
    double               tan2_select;    /* select = angle: the cone of the first surface */
    double               tan2_cone;      /* the miss cone, -1 off */
} ray_search;

static int background_label(const ray_search *s, size_t i, int32_t l)
{
    size_t n = (size_t)s->t->w * s->t->h;
    return l <= 0 || (size_t)l > n || (s->support && s->support[i]) || is_support(s->t, l, s->total, s->p);
}

/* Point q (pixel i) outside the cylinder: only a candidate for the miss
 * cone, used when the cylinder holds nothing but background. */
static void consider_for_cone(const ray_search *s, size_t i, const double q[3], double lam, double perp2,
                              const int32_t *reject, int n_reject, ray_hits *h, double *cone_a2)
{
    if (h->best_i >= 0 || perp2 > s->tan2_cone * lam * lam)
        return;
    double a2 = perp2 / (lam * lam);
    if (a2 >= *cone_a2)
        return;
    int32_t l = s->labels[i];
    if (background_label(s, i, l) || rejected(reject, n_reject, l) || body_has(&s->m, q))
        return;
    *cone_a2 = a2;
    h->cone_lambda = lam;
    h->cone_i = (long)i;
}

/* One pass: every valid pixel in front of the fingertip, outside the body
 * and not in a rejected segment, ranked by the distance from the fingertip
 * (thesis), or with select = angle that distance within the select cone,
 * and past it the angle to the ray. */
static ray_hits scan_ray(const ray_search *s, const int32_t *reject, int n_reject)
{
    const target_finder *t = s->t;
    const frame *f = s->f;
    const int by_angle = s->p->select == TARGET_SELECT_ANGLE;
    ray_hits h = { .best_i = -1, .bg_i = -1, .cone_i = -1, .snap_a2 = -1 };
    double best_key = INFINITY, bg_d2 = INFINITY, cone_a2 = INFINITY;
    for (int y = 0; y < t->h; y++)
        for (int x = 0; x < t->w; x++) {
            size_t i = (size_t)y * t->w + x;
            float z = f->depth_mm[i];
            if (z <= 0) continue;
            double q[3];
            frame_backproject(f, x, y, z, q);
            double v[3] = { q[0] - s->o[0], q[1] - s->o[1], q[2] - s->o[2] };
            double lam = dot3(v, s->d);
            if (lam <= s->p->min_lambda_m) continue;
            double d2 = dot3(v, v), perp2 = d2 - lam * lam;
            if (perp2 > s->rr2) {
                consider_for_cone(s, i, q, lam, perp2, reject, n_reject, &h, &cone_a2);
                continue;
            }
            double a2 = perp2 / (lam * lam);
            double key = !by_angle || a2 <= s->tan2_select ? d2 : SELECT_OUTSIDE + a2;
            if (key >= best_key && d2 >= bg_d2) continue;
            if (body_has(&s->m, q)) continue;
            int32_t l = s->labels[i];
            if (rejected(reject, n_reject, l)) continue;
            if (background_label(s, i, l)) {
                h.n_background++;
                if (d2 < bg_d2) {
                    bg_d2 = d2;
                    h.bg_lambda = lam;
                    h.bg_i = (long)i;
                }
                continue;
            }
            if (key >= best_key) continue;
            best_key = key;
            h.best_lambda = lam;
            h.best_i = (long)i;
        }
    if (h.best_i < 0 && h.cone_i >= 0) {
        /* The ray passes the object and meets the table, or meets no depth
         * at all (a dark, shiny or transparent surface, a shadow): take the
         * object nearest the ray in angle (the pointing error is angular). */
        h.best_i = h.cone_i;
        h.best_lambda = h.cone_lambda;
        h.snap_a2 = cone_a2;
    }
    return h;
}

/* A hit segment that is mostly the person may be the person joined to
 * the object the hand rests on or points at from close by (depth runs on
 * through the contact, so FH and the support merge give one segment; on
 * the generated scenes 9 of seed 2's 11 missed targets, with 51-67 % of
 * the segment in the arm's capsules). The hit pixel lies outside the body
 * model (scan_ray), so the segment's pixels outside it (hands included)
 * that are 8-connected to the hit are the object's side of the join.
 * Writes s->split: the labels, with seg's other pixels 0; returns that
 * part's pixels (0 when it is under body_split_min_px: the person's own
 * hand or sleeve, rejected as before). */
static long split_from_body(const ray_search *s, long hit)
{
    static const int dx[8] = { 1, -1, 0, 0, 1, 1, -1, -1 }, dy[8] = { 0, 0, 1, -1, 1, -1, 1, -1 };
    const int w = s->t->w, h = s->t->h;
    const size_t n = (size_t)w * h;
    const int32_t seg = s->labels[hit];
    const float *d = s->f->depth_mm;
    memset(s->seen, 0, n);
    long head = 0, tail = 0;
    s->queue[tail++] = (int32_t)hit;
    s->seen[hit] = 1;
    while (head < tail) {
        const int32_t i = s->queue[head++];
        const int x = i % w, y = i / w;
        for (int k = 0; k < 8; k++) {
            const int xj = x + dx[k], yj = y + dy[k];
            if (xj < 0 || yj < 0 || xj >= w || yj >= h) continue;
            const size_t j = (size_t)yj * w + xj;
            if (s->seen[j] || s->labels[j] != seg || d[j] <= 0) continue;
            double q[3];
            frame_backproject(s->f, xj, yj, d[j], q);
            if (body_has(&s->m, q)) continue;
            s->seen[j] = 1;
            s->queue[tail++] = (int32_t)j;
        }
    }
    if (tail < s->p->body_split_min_px) return 0;
    for (size_t i = 0; i < n; i++)
        s->split[i] = s->labels[i] == seg && !s->seen[i] ? 0 : s->labels[i];
    return tail;
}

/* The hit along the ray. A segment that is mostly the person (a hand the
 * noisy body model misses, merged with its arm) is cut down to its part
 * off the body (split_from_body) or, when none is left, rejected and the
 * search repeated, up to TARGET_MAX_REJECT times. */
static ray_hits find_hit(const ray_search *s)
{
    int32_t reject[TARGET_MAX_REJECT];
    int n_reject = 0;
    for (;;) {
        ray_hits h = scan_ray(s, reject, n_reject);
        h.split_px = 0;
        if (h.best_i < 0 || n_reject == TARGET_MAX_REJECT ||
            body_fraction(s->t, s->f, s->labels, s->labels[h.best_i], s->b, s->p) <= s->p->body_segment_frac)
            return h;
        if (s->p->body_split_min_px > 0 && (h.split_px = split_from_body(s, h.best_i)) > 0)
            return h;
        reject[n_reject++] = s->labels[h.best_i];
    }
}

/* Whether the ray's origin is the measured end of the pointing arm: the
 * arm_depth ray (not its fallback), and its origin no more than
 * tip_short_max_m short of the HandTipLeft joint along the ray (an arm
 * cut short, at a gap where the hand is occluded, would free the hand). */
static int arm_end_measured(const skel_body *b, const target_params *p, const target_result *r)
{
    if (p->tip_free_past_m < 0 || r->ray_kind != TARGET_RAY_ARM_DEPTH) return 0;
    const double *tip = b->joints[SKEL_HAND_TIP_LEFT].cam;
    double v[3] = { tip[0] - r->ray_origin_cam[0], tip[1] - r->ray_origin_cam[1], tip[2] - r->ray_origin_cam[2] };
    return dot3(v, r->ray_dir_cam) <= p->tip_short_max_m;
}

/* The arm's end along the axis is binned this finely, over at most
 * TRIM_BINS bins (16 cm: tip_trim_max_m and the arm before it), in a tube
 * of TRIM_TUBE_M about the axis: a finger's radius (1 cm) and the axis's
 * offset at its end (docs/perception.md: 4 mm p90) with room to spare,
 * narrow enough that an object beside the finger stays out. */
#define TRIM_BIN_M  0.005
#define TRIM_BINS   32
#define TRIM_TUBE_M 0.03
/* Labels tallied for the last centimetre of the arm: a few segments meet
 * there at most. */
#define TRIM_LABELS 8

/* An object the finger touches or nearly touches continues the arm's
 * points along the axis when it is no wider than the finger (the taper
 * rule cannot see it): the arm_depth origin then lies inside it, up to
 * about 5 cm, and the object lies behind the ray's start. FH still parts
 * the two (colour, and the depth gap at the fingertip). So: the segment
 * holding most of the tube's pixels in the arm's last centimetre, when it
 * is an object (not segment 0, not support) and holds the end only, over
 * at most tip_trim_max_m, with another segment (the arm) the majority
 * before it, is cut off the arm: the origin moves back to that
 * segment's first point. Uses t->queue. Returns how far it moved (m), 0
 * when it did not. */
static double trim_arm_end(target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                           long total, const target_params *p, target_result *r)
{
    if (p->tip_trim_max_m <= 0 || r->ray_kind != TARGET_RAY_ARM_DEPTH) return 0;
    const double *o = r->ray_origin_cam, *d = r->ray_dir_cam;
    const double window = TRIM_BINS * TRIM_BIN_M, tube2 = TRIM_TUBE_M * TRIM_TUBE_M;
    const size_t n = (size_t)t->w * t->h;
    /* The tube's pixels lie in the box of the window's two ends, projected,
     * widened by the tube's radius at the nearer end. */
    int x0 = 0, y0 = 0, x1 = t->w - 1, y1 = t->h - 1;
    double e0[3], uv0[2], uv1[2];
    for (int k = 0; k < 3; k++) e0[k] = o[k] - window * d[k];
    const double z_near = fmin(o[2], e0[2]) - TRIM_TUBE_M;
    if (z_near > 0) {
        frame_project(f, o, uv0);
        frame_project(f, e0, uv1);
        const double rad = fmax(f->cam.fx, f->cam.fy) * TRIM_TUBE_M / z_near + 1;
        x0 = (int)fmax(x0, floor(fmin(uv0[0], uv1[0]) - rad));
        x1 = (int)fmin(x1, ceil(fmax(uv0[0], uv1[0]) + rad));
        y0 = (int)fmax(y0, floor(fmin(uv0[1], uv1[1]) - rad));
        y1 = (int)fmin(y1, ceil(fmax(uv0[1], uv1[1]) + rad));
    }
    long m = 0;
    int32_t lab[TRIM_LABELS];
    long cnt[TRIM_LABELS];
    int nl = 0;
    for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++) {
        const size_t i = (size_t)y * t->w + x;
        const float z = f->depth_mm[i];
        if (z <= 0) continue;
        double q[3];
        frame_backproject(f, x, y, z, q);
        double v[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] };
        double lam = dot3(v, d);
        if (lam > 0 || lam < -window || dot3(v, v) - lam * lam > tube2) continue;
        if (labels[i] <= 0 || (size_t)labels[i] > n || (support && support[i])) continue;   /* no segment */
        t->queue[m++] = (int32_t)i;
        if (lam < -2 * TRIM_BIN_M) continue;
        int k = 0;
        while (k < nl && lab[k] != labels[i]) k++;
        if (k == nl) {
            if (nl == TRIM_LABELS) continue;
            lab[nl] = labels[i];
            cnt[nl++] = 0;
        }
        cnt[k]++;
    }
    int best = -1;
    for (int k = 0; k < nl; k++)
        if (best < 0 || cnt[k] > cnt[best]) best = k;
    if (best < 0) return 0;
    const int32_t end = lab[best];
    if (end <= 0 || (size_t)end > n || is_support(t, end, total, p)) return 0;
    long n_end[TRIM_BINS] = { 0 }, n_other[TRIM_BINS] = { 0 };
    double lam_min[TRIM_BINS];
    for (int b = 0; b < TRIM_BINS; b++) lam_min[b] = 0;
    for (long k = 0; k < m; k++) {
        const size_t i = (size_t)t->queue[k];
        double q[3];
        frame_backproject(f, (double)(i % t->w), (double)(i / t->w), f->depth_mm[i], q);
        double v[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] };
        double lam = dot3(v, d);
        int b = (int)(-lam / TRIM_BIN_M);
        if (b >= TRIM_BINS) b = TRIM_BINS - 1;
        if (labels[i] == end) {
            n_end[b]++;
            if (lam < lam_min[b]) lam_min[b] = lam;
        } else {
            n_other[b]++;
        }
    }
    /* The run of bins the end's segment holds, from the end back. */
    int b = 0;
    double start = 0;
    while (b < TRIM_BINS && n_end[b] >= n_other[b]) {
        if (n_end[b] > 0) start = lam_min[b];
        b++;
    }
    if (b == TRIM_BINS || -start > p->tip_trim_max_m) return 0;   /* the arm itself, or too long */
    for (int k = 0; k < 3; k++) r->ray_origin_cam[k] += start * d[k];
    return -start;
}

int target_from_skeleton(target_finder *t, const frame *f, const int32_t *labels,
                         const uint8_t *support, const target_params *p, target_result *r,
                         char *err, size_t err_len)
{
    memset(r, 0, sizeof *r);
    if (f->width != t->w || f->height != t->h) {
        snprintf(err, err_len, "target: frame %dx%d, finder made for %dx%d", f->width, f->height,
                 t->w, t->h);
        return PNC_E_USAGE;
    }
    if (!f->has_skeleton) {
        snprintf(err, err_len, "no skeleton for this frame (give --target-pixel u,v)");
        return PNC_E_NO_BODY;
    }
    if (f->skel.n_bodies == 0) {
        snprintf(err, err_len, "no body in the skeleton frame");
        return PNC_E_NO_BODY;
    }
    const skel_body *b = pointing_body(&f->skel);
    int rc = choose_ray(t, f, support, b, p, r, err, err_len);
    if (rc != PNC_OK)
        return rc;
    const long total = count_segments(t, f, labels);
    r->tip_trim_m = trim_arm_end(t, f, labels, support, total, p, r);
    const double ts = tan(p->select_cone_deg * M_PI / 180.0), tc = tan(p->miss_cone_deg * M_PI / 180.0);
    const ray_search s = {
        .t = t, .split = t->split, .seen = t->region, .queue = t->queue, .f = f, .labels = labels, .support = support, .b = b, .p = p,
        .o = r->ray_origin_cam, .d = r->ray_dir_cam,
        .m = { .b = b, .p = p, .free_past = arm_end_measured(b, p, r), .o = r->ray_origin_cam, .d = r->ray_dir_cam },
        .total = total,
        .rr2 = p->ray_radius_m * p->ray_radius_m,
        .tan2_select = ts * ts,
        .tan2_cone = p->miss_cone_deg > 0 ? tc * tc : -1,
    };
    ray_hits h = find_hit(&s);
    if (h.best_i >= 0) {
        r->hit_u = (int)(h.best_i % t->w);
        r->hit_v = (int)(h.best_i / t->w);
        frame_backproject(f, r->hit_u, r->hit_v, f->depth_mm[h.best_i], r->hit_cam);
        r->lambda_m = h.best_lambda;
        if (h.snap_a2 >= 0) {
            r->snapped = 1;
            r->snap_deg = atan(sqrt(h.snap_a2)) * 180.0 / M_PI;
        }
        r->split_px = h.split_px;
        if (h.split_px > 0) fill_result(t, f, t->split, support, labels[h.best_i], p, &s.m, r);
        else fill_result(t, f, labels, support, labels[h.best_i], p, NULL, r);
        return PNC_OK;
    }
    if (h.n_background == 0) {
        snprintf(err, err_len, "the ray hits nothing within %.3g m of it, in front of the hand",
                 p->ray_radius_m);
        return PNC_E_NO_HIT;
    }
    /* Place: the hit point is the nearest background point. */
    r->segment = 0;
    r->hit_u = (int)(h.bg_i % t->w);
    r->hit_v = (int)(h.bg_i / t->w);
    frame_backproject(f, r->hit_u, r->hit_v, f->depth_mm[h.bg_i], r->hit_cam);
    calib_cam_to_robot(&f->T_robot_cam, r->hit_cam, r->hit_robot);
    r->lambda_m = h.bg_lambda;
    snprintf(err, err_len, "the ray hits only segment 0 or the table/floor (%ld points near it)",
             h.n_background);
    return PNC_E_BACKGROUND;
}

static void pixel_ray(const frame *f, double x, double y, double d[3])
{
    d[0] = (x - f->cam.cx) / f->cam.fx;
    d[1] = (y - f->cam.cy) / f->cam.fy;
    d[2] = 1.0;
    double l = sqrt(dot3(d, d));
    for (int k = 0; k < 3; k++) d[k] /= l;
}

/* The clicked pixel (u, v) has no depth or lies in segment 0: the valid
 * pixel of an object (a segment, not support) whose camera ray makes the
 * smallest angle with (u, v)'s, within miss_cone_deg (the ray's rule).
 * Its index, or -1; *a_deg the angle. */
static long snap_pixel(const target_finder *t, const frame *f, const int32_t *labels, const uint8_t *support,
                       long total, const target_params *p, int u, int v, double *a_deg)
{
    const size_t n = (size_t)t->w * t->h;
    const double cone = p->miss_cone_deg * M_PI / 180.0, cos_cone = cos(cone);
    double d0[3];
    pixel_ray(f, u, v, d0);
    /* The cone's pixel radius: tan(cone) x the focal length, widened for
     * the pixels off the axis (their rays spread less per pixel). */
    const double fmax = f->cam.fx > f->cam.fy ? f->cam.fx : f->cam.fy;
    const int rad = (int)ceil(2.0 * tan(cone) * fmax) + 1;
    int x0 = u - rad < 0 ? 0 : u - rad, x1 = u + rad >= t->w ? t->w - 1 : u + rad;
    int y0 = v - rad < 0 ? 0 : v - rad, y1 = v + rad >= t->h ? t->h - 1 : v + rad;
    long best = -1;
    double best_c = cos_cone;
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            size_t i = (size_t)y * t->w + x;
            int32_t l = labels[i];
            if (f->depth_mm[i] <= 0 || l <= 0 || (size_t)l > n || (support && support[i]) ||
                is_support(t, l, total, p))
                continue;
            double d[3];
            pixel_ray(f, x, y, d);
            double c = dot3(d, d0);
            if (c > best_c || (best < 0 && c >= best_c)) {
                best_c = c;
                best = (long)i;
            }
        }
    if (best >= 0) *a_deg = acos(best_c > 1.0 ? 1.0 : best_c) * 180.0 / M_PI;
    return best;
}

int target_from_pixel(target_finder *t, const frame *f, const int32_t *labels,
                      const uint8_t *support, int u, int v, const target_params *p,
                      target_result *r, char *err, size_t err_len)
{
    memset(r, 0, sizeof *r);
    if (f->width != t->w || f->height != t->h) {
        snprintf(err, err_len, "target: frame %dx%d, finder made for %dx%d", f->width, f->height,
                 t->w, t->h);
        return PNC_E_USAGE;
    }
    if (u < 0 || v < 0 || u >= f->width || v >= f->height) {
        snprintf(err, err_len, "target pixel (%d, %d) is outside the %dx%d image", u, v,
                 f->width, f->height);
        return PNC_E_USAGE;
    }
    const size_t n = (size_t)t->w * t->h;
    size_t i = (size_t)v * t->w + u;
    const long total = count_segments(t, f, labels);
    int32_t l = labels[i];
    if ((f->depth_mm[i] <= 0 || l <= 0 || (size_t)l > n) && !(support && support[i]) && p->miss_cone_deg > 0) {
        double a_deg;
        long j = snap_pixel(t, f, labels, support, total, p, u, v, &a_deg);
        if (j >= 0) {
            r->snapped = 1;
            r->snap_deg = a_deg;
            i = (size_t)j;
            u = (int)(i % t->w);
            v = (int)(i / t->w);
            l = labels[i];
        }
    }
    if (f->depth_mm[i] <= 0) {
        snprintf(err, err_len, "target pixel (%d, %d) has no depth, nor an object within %.3g deg", u, v,
                 p->miss_cone_deg);
        return PNC_E_NO_HIT;
    }
    if (l <= 0 || (size_t)l > n) {
        snprintf(err, err_len, "target pixel (%d, %d) is in segment 0 (ignored), no object within %.3g deg",
                 u, v, p->miss_cone_deg);
        return PNC_E_BACKGROUND;
    }
    if (support && support[i]) {
        snprintf(err, err_len, "target pixel (%d, %d) is on the table/floor plane", u, v);
        return PNC_E_BACKGROUND;
    }
    if (is_support(t, l, total, p)) {
        snprintf(err, err_len, "target pixel (%d, %d) is on the table/floor (segment %d, %d%% of the points)",
                 u, v, l, (int)(100.0 * t->valid_count[l] / (double)total));
        return PNC_E_BACKGROUND;
    }
    r->ray_kind = TARGET_FROM_PIXEL;
    frame_backproject(f, u, v, f->depth_mm[i], r->hit_cam);
    double len = sqrt(dot3(r->hit_cam, r->hit_cam));
    for (int k = 0; k < 3; k++) {
        r->ray_origin_cam[k] = 0;
        r->ray_dir_cam[k] = r->hit_cam[k] / len;
    }
    r->lambda_m = len;
    r->hit_u = u;
    r->hit_v = v;
    fill_result(t, f, labels, support, l, p, NULL, r);
    return PNC_OK;
}

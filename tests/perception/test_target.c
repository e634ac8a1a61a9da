/* test_target.c — target identification: every click target of the real
 * frames' MANIFEST.md, and a hand-built frame with a person pointing,
 * where the person's own arm must never be selected (erratum E7). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "perception_c/input/frame.h"
#include "perception_c/pipeline/params.h"
#include "perception_c/pipeline/pipeline.h"
#include "perception_c/common/status.h"
#include "perception_c/target/target.h"
#include "tests/perception/testdata.h"

/* ---- click targets of MANIFEST.md ---- */

typedef struct {
    char folder[64], object[64];
    int u, v, box[4];
} click;

/* Reads the rows of the "Click targets" table. */
static int read_clicks(click *out, int max)
{
    char path[4096], line[512];
    snprintf(path, sizeof path, "%s/MANIFEST.md", td_real_root());
    FILE *fp = fopen(path, "r");
    ck_assert_msg(fp != NULL, "%s: cannot open", path);
    int in = 0, n = 0;
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "## ", 3) == 0) in = strstr(line, "Click targets") != NULL;
        if (!in || line[0] != '|' || n == max) continue;
        char f[4][128];
        if (sscanf(line, "| %127[^|]| %127[^|]| %127[^|]| %127[^|]|", f[0], f[1], f[2], f[3]) != 4)
            continue;
        click c;
        if (sscanf(f[2], "%d %d", &c.u, &c.v) != 2) continue;   /* header, rule */
        if (sscanf(f[3], "%d %d %d %d", &c.box[0], &c.box[1], &c.box[2], &c.box[3]) != 4) continue;
        sscanf(f[0], "%63s", c.folder);
        snprintf(c.object, sizeof c.object, "%.*s", (int)strcspn(f[1], "|") - 1, f[1]);
        out[n++] = c;
    }
    fclose(fp);
    return n;
}

START_TEST(every_click_target_selects_its_object)
{
    click clicks[32];
    int n = read_clicks(clicks, 32);
    ck_assert_int_ge(n, 8);
    pnc_params P;
    params_default(&P);
    pipeline *pl = pipeline_create(&P);
    frame *f = frame_create();
    for (int i = 0; i < n; i++) {
        const click *c = &clicks[i];
        char path[4096], err[512];
        snprintf(path, sizeof path, "%s/%s", td_real_root(), c->folder);
        ck_assert_msg(frame_load(f, path, 0, err, sizeof err) == 0, "%s", err);
        ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
        target_result r;
        int uv[2] = { c->u, c->v };
        int rc = pipeline_target(pl, uv, &r, err, sizeof err);
        ck_assert_msg(rc == 0, "%s %s: %s", c->folder, c->object, err);
        const int32_t *l = pipeline_labels(pl);
        const int w = f->width;
        /* The segment contains the clicked pixel. */
        ck_assert_int_eq(l[c->v * w + c->u], r.segment);
        ck_assert_int_gt(r.segment, 0);
        /* It lies mostly inside the object's box. */
        long in = 0, all = 0;
        for (int y = 0; y < f->height; y++)
            for (int x = 0; x < w; x++) {
                if (l[y * w + x] != r.segment) continue;
                all++;
                in += x >= c->box[0] && x <= c->box[2] && y >= c->box[1] && y <= c->box[3];
            }
        double frac = (double)in / (double)all;
        printf("click %s '%s' (%d,%d): segment %d, %ld px, %.1f%% in box, P_raw %zu, P_ext %zu\n",
               c->folder, c->object, c->u, c->v, r.segment, all, 100 * frac, r.n_raw, r.n_extended);
        ck_assert_msg(frac >= 0.8, "%s %s: only %.2f of the segment in the box", c->folder,
                      c->object, frac);
        /* Not the floor or table: no bigger than the object's box. */
        long box_area = (long)(c->box[2] - c->box[0] + 1) * (c->box[3] - c->box[1] + 1);
        ck_assert_int_le(all, box_area);
        /* P_raw: the segment's valid pixels; P_extended: the valid pixels
         * of its bounding box, a superset. */
        const frame *pf = pipeline_frame(pl);
        ck_assert_int_gt(r.n_raw, 0);
        ck_assert_int_ge(r.n_extended, r.n_raw);
        for (size_t k = 0; k < r.n_raw; k++) {
            const target_point *tp = &r.p_raw[k];
            ck_assert_int_eq(l[tp->v * w + tp->u], r.segment);
            ck_assert_float_eq_tol(tp->xyz[2], pf->depth_mm[tp->v * w + tp->u] * 0.001f, 1e-6f);
        }
        /* With the object grown, P_extended is its box's, which holds the
         * segment's box and the object's points. */
        for (int a = 0; a < 2; a++) {
            ck_assert_int_le(r.object_bbox[a], r.bbox[a]);
            ck_assert_int_ge(r.object_bbox[a + 2], r.bbox[a + 2]);
        }
        ck_assert_ptr_nonnull(r.object);
        size_t n_obj = 0;
        for (size_t k = 0; k < r.n_extended; k++) {
            const target_point *tp = &r.p_extended[k];
            ck_assert(tp->u >= r.object_bbox[0] && tp->u <= r.object_bbox[2] && tp->v >= r.object_bbox[1] &&
                      tp->v <= r.object_bbox[3]);
            n_obj += r.object[k] & 1;
        }
        ck_assert_int_eq(n_obj, r.n_object);
        ck_assert_int_ge(r.n_object, r.n_raw / 2);
        /* The hit is the clicked pixel, back-projected. */
        double q[3];
        frame_backproject(pf, c->u, c->v, pf->depth_mm[c->v * w + c->u], q);
        for (int k = 0; k < 3; k++) ck_assert_double_eq_tol(r.hit_cam[k], q[k], 1e-12);
    }
    frame_destroy(f);
    pipeline_destroy(pl);
}
END_TEST

START_TEST(click_failures)
{
    pnc_params P;
    params_default(&P);
    pipeline *pl = pipeline_create(&P);
    frame *f = frame_create();
    char path[4096], err[512];
    snprintf(path, sizeof path, "%s/pcl_milk", td_real_root());
    ck_assert_int_eq(frame_load(f, path, 0, err, sizeof err), 0);
    ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
    target_result r;
    int out[2] = { 640, 10 };
    ck_assert_int_eq(pipeline_target(pl, out, &r, err, sizeof err), PNC_E_USAGE);
    /* The carpet in front of the bottles is the floor. */
    int floor_px[2] = { 320, 330 };
    ck_assert_int_eq(pipeline_target(pl, floor_px, &r, err, sizeof err), PNC_E_BACKGROUND);
    ck_assert_ptr_nonnull(strstr(err, "table/floor"));
    /* A pixel without depth and no object within the miss cone. */
    pipeline_destroy(pl);
    P.target.miss_cone_deg = 0;
    pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, f, err, sizeof err), 0);
    const frame *pf = pipeline_frame(pl);
    int found = 0;
    for (int i = 0; i < pf->width * pf->height && !found; i++)
        if (pf->depth_mm[i] == 0) {
            int uv[2] = { i % pf->width, i / pf->width };
            ck_assert_int_eq(pipeline_target(pl, uv, &r, err, sizeof err), PNC_E_NO_HIT);
            ck_assert_ptr_nonnull(strstr(err, "has no depth"));
            found = 1;
        }
    ck_assert(found);
    frame_destroy(f);
    pipeline_destroy(pl);
}
END_TEST

/* ---- a person pointing, built by hand ---- */

enum { W = 200, H = 150 };
enum { M_WALL = 0, M_OBJECT = 1, M_ARM = 2, M_BODY = 3 };

typedef struct {
    double c[3], r;
    int mat;
} sphere;

typedef struct {
    frame *f;
    unsigned char mat[W * H];
    sphere s[400];
    int ns;
    double tip[3], dir[3];
    skel_body body;
} scene;

static void add_sphere(scene *sc, const double c[3], double r, int mat)
{
    ck_assert_int_lt(sc->ns, 400);
    sphere *s = &sc->s[sc->ns++];
    memcpy(s->c, c, sizeof s->c);
    s->r = r;
    s->mat = mat;
}

/* A capsule as a row of spheres 5 mm apart. */
static void add_capsule(scene *sc, const double a[3], const double b[3], double r, int mat)
{
    double d[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    int n = (int)(len / 0.005) + 1;
    for (int i = 0; i <= n; i++) {
        double t = (double)i / n, c[3] = { a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2] };
        add_sphere(sc, c, r, mat);
    }
}

static void set_joint(skel_body *b, int j, const double p[3], int tracking)
{
    skel_joint *jt = &b->joints[j];
    for (int k = 0; k < 3; k++) jt->cam[k] = p[k];
    jt->kinect[0] = -p[0];
    jt->kinect[1] = -p[1];
    jt->kinect[2] = p[2];
    jt->tracking = tracking;
}

static void lin(double out[3], const double a[3], double t, const double d[3])
{
    for (int k = 0; k < 3; k++) out[k] = a[k] + t * d[k];
}

/* Renders the scene: a wall 2.5 m away (the big support segment), a red
 * ball, and a person whose left arm points along dir from the fingertip;
 * the fingers reach 3 cm past the HandTipLeft joint, on the ray. */
static void build_scene(scene *sc, const double target[3])
{
    memset(sc, 0, sizeof *sc);
    sc->f = frame_create();
    ck_assert_int_eq(frame_resize(sc->f, W, H), 0);
    sc->f->cam = (camera_intrinsics){ 150, 150, 100, 75, 0.001 };
    const double ball[3] = { 0.25, 0.10, 1.8 };
    add_sphere(sc, ball, 0.12, M_OBJECT);

    /* The person stands left of the ball and points across the scene,
     * so the camera sees the hand from the side. */
    const double tip[3] = { -0.12, 0.0, 1.55 };
    double d[3] = { target[0] - tip[0], target[1] - tip[1], target[2] - tip[2] };
    double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; k++) d[k] /= l;
    memcpy(sc->tip, tip, sizeof tip);
    memcpy(sc->dir, d, sizeof d);
    double hand[3], wrist[3], elbow[3], fingers[3];
    lin(hand, tip, -0.05, d);
    lin(wrist, tip, -0.09, d);
    lin(elbow, wrist, -0.26, d);
    lin(fingers, tip, 0.03, d);
    const double shoulder[3] = { -0.55, -0.15, 1.6 }, spine_sh[3] = { -0.7, -0.17, 1.65 },
                 neck[3] = { -0.7, -0.25, 1.65 }, head[3] = { -0.7, -0.36, 1.65 },
                 spine_mid[3] = { -0.7, 0.05, 1.65 }, spine_base[3] = { -0.7, 0.3, 1.65 },
                 sh_r[3] = { -0.85, -0.15, 1.7 }, el_r[3] = { -0.87, 0.1, 1.7 },
                 wr_r[3] = { -0.87, 0.3, 1.7 }, ha_r[3] = { -0.87, 0.36, 1.7 },
                 hip_l[3] = { -0.62, 0.33, 1.65 }, hip_r[3] = { -0.78, 0.33, 1.65 },
                 kn_l[3] = { -0.62, 0.75, 1.65 }, kn_r[3] = { -0.78, 0.75, 1.65 };
    /* Body model drawn into the images. */
    add_capsule(sc, elbow, fingers, 0.035, M_ARM);
    add_capsule(sc, shoulder, elbow, 0.045, M_ARM);
    add_capsule(sc, spine_base, spine_sh, 0.13, M_BODY);
    add_sphere(sc, head, 0.1, M_BODY);
    add_capsule(sc, sh_r, ha_r, 0.045, M_BODY);

    /* Skeleton. */
    skel_body *b = &sc->body;
    b->tracking = 2;
    const struct { int j; const double *p; } js[] = {
        { SKEL_SPINE_BASE, spine_base }, { SKEL_SPINE_MID, spine_mid }, { SKEL_NECK, neck },
        { SKEL_HEAD, head }, { SKEL_SHOULDER_LEFT, shoulder }, { SKEL_ELBOW_LEFT, elbow },
        { SKEL_WRIST_LEFT, wrist }, { SKEL_HAND_LEFT, hand }, { SKEL_SHOULDER_RIGHT, sh_r },
        { SKEL_ELBOW_RIGHT, el_r }, { SKEL_WRIST_RIGHT, wr_r }, { SKEL_HAND_RIGHT, ha_r },
        { SKEL_HIP_LEFT, hip_l }, { SKEL_KNEE_LEFT, kn_l }, { SKEL_ANKLE_LEFT, kn_l },
        { SKEL_FOOT_LEFT, kn_l }, { SKEL_HIP_RIGHT, hip_r }, { SKEL_KNEE_RIGHT, kn_r },
        { SKEL_ANKLE_RIGHT, kn_r }, { SKEL_FOOT_RIGHT, kn_r }, { SKEL_SPINE_SHOULDER, spine_sh },
        { SKEL_HAND_TIP_LEFT, tip }, { SKEL_THUMB_LEFT, hand }, { SKEL_HAND_TIP_RIGHT, ha_r },
        { SKEL_THUMB_RIGHT, ha_r },
    };
    for (size_t i = 0; i < sizeof js / sizeof js[0]; i++) set_joint(b, js[i].j, js[i].p, 2);

    /* Ray cast every pixel. */
    static const uint8_t colors[4][3] = { { 128, 128, 120 }, { 200, 30, 30 }, { 225, 180, 150 },
                                          { 40, 60, 170 } };
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            double r[3] = { (u - 100) / 150.0, (v - 75) / 150.0, 1 };
            double rl = sqrt(r[0] * r[0] + r[1] * r[1] + 1);
            for (int k = 0; k < 3; k++) r[k] /= rl;
            double best = 2.5 / r[2];
            int mat = M_WALL;
            for (int i = 0; i < sc->ns; i++) {
                const sphere *s = &sc->s[i];
                double bq = r[0] * s->c[0] + r[1] * s->c[1] + r[2] * s->c[2];
                double cq = s->c[0] * s->c[0] + s->c[1] * s->c[1] + s->c[2] * s->c[2] - s->r * s->r;
                double disc = bq * bq - cq;
                if (disc < 0) continue;
                double t = bq - sqrt(disc);
                if (t > 0 && t < best) {
                    best = t;
                    mat = s->mat;
                }
            }
            size_t i = (size_t)v * W + u;
            sc->mat[i] = (unsigned char)mat;
            memcpy(sc->f->rgb + 3 * i, colors[mat], 3);
            sc->f->depth_mm[i] = (float)(best * r[2] * 1000.0);
        }
    sc->f->has_skeleton = 1;
    sc->f->skel.n_bodies = 1;
    sc->f->skel.bodies[0] = *b;
}

static int run_target(scene *sc, const pnc_params *P, target_result *r, pipeline **plo)
{
    char err[512];
    pipeline *pl = pipeline_create(P);
    ck_assert_int_eq(pipeline_segment(pl, sc->f, err, sizeof err), 0);
    int rc = pipeline_target(pl, NULL, r, err, sizeof err);
    *plo = pl;
    return rc;
}

/* Counts the selected segment's pixels of material mat. */
static long seg_pixels(const scene *sc, const pipeline *pl, int seg, int mat)
{
    const int32_t *l = pipeline_labels(pl);
    long n = 0;
    for (int i = 0; i < W * H; i++) n += l[i] == seg && sc->mat[i] == mat;
    return n;
}

START_TEST(pointing_selects_the_ball_not_the_arm)
{
    static scene sc;
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ELBOW_WRIST;   /* this scene's arm is built for the thesis ray */
    target_result r;
    pipeline *pl;
    int rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ELBOW_WRIST);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_OBJECT);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_BODY), 0);
    ck_assert_int_gt(seg_pixels(&sc, pl, r.segment, M_OBJECT), 0);
    /* The hit lies on the ball's surface, in front of the fingertip. */
    double dc[3] = { r.hit_cam[0] - ball[0], r.hit_cam[1] - ball[1], r.hit_cam[2] - ball[2] };
    ck_assert_double_eq_tol(sqrt(dc[0] * dc[0] + dc[1] * dc[1] + dc[2] * dc[2]), 0.12, 0.02);
    ck_assert_double_gt(r.lambda_m, 0.25);
    /* hit_robot is the default calibration applied to hit_cam. */
    double q[3];
    calib_cam_to_robot(&sc.f->T_robot_cam, r.hit_cam, q);
    for (int k = 0; k < 3; k++) ck_assert_double_eq_tol(r.hit_robot[k], q[k], 1e-12);
    pipeline_destroy(pl);

    /* Control: without the body model (the thesis as written) the
     * fingers on the ray are what is "pointed at" — the scene does test E7. */
    P.target.body_radius_m = 0;
    P.target.hand_radius_m = 0;
    P.target.select = TARGET_SELECT_NEAREST;   /* and its rule: nearest the fingertip */
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_ARM);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

/* Blanks the depth of the disc of radius rad pixels around the pixel of
 * point c, and (wall) the whole wall: a shiny or dark patch, and a
 * background beyond the sensor's range. */
static void punch_hole(scene *sc, const double c[3], int rad, int wall, int *cu, int *cv)
{
    *cu = (int)lround(100 + 150 * c[0] / c[2]);
    *cv = (int)lround(75 + 150 * c[1] / c[2]);
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            size_t i = (size_t)v * W + u;
            if ((u - *cu) * (u - *cu) + (v - *cv) * (v - *cv) <= rad * rad || (wall && sc->mat[i] == M_WALL))
                sc->f->depth_mm[i] = 0;
        }
}

START_TEST(click_in_a_depth_hole_takes_the_nearest_object_pixel)
{
    static scene sc;
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    int cu, cv;
    punch_hole(&sc, ball, 4, 0, &cu, &cv);
    pnc_params P;
    params_default(&P);
    char err[512];
    pipeline *pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, sc.f, err, sizeof err), 0);
    target_result r;
    int uv[2] = { cu, cv };
    ck_assert_msg(pipeline_target(pl, uv, &r, err, sizeof err) == PNC_OK, "%s", err);
    ck_assert_int_eq(r.snapped, 1);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_OBJECT);
    /* The nearest pixel with depth is just outside the 4-pixel hole. */
    int du = r.hit_u - cu, dv = r.hit_v - cv;
    ck_assert_int_gt(du * du + dv * dv, 16);
    ck_assert_int_le(du * du + dv * dv, 25);
    ck_assert_double_gt(r.snap_deg, 0.0);
    ck_assert_double_le(r.snap_deg, P.target.miss_cone_deg);
    ck_assert_int_gt(seg_pixels(&sc, pl, r.segment, M_OBJECT), 0);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    pipeline_destroy(pl);
    /* Without the cone the hole is what it was. */
    P.target.miss_cone_deg = 0;
    pl = pipeline_create(&P);
    ck_assert_int_eq(pipeline_segment(pl, sc.f, err, sizeof err), 0);
    ck_assert_int_eq(pipeline_target(pl, uv, &r, err, sizeof err), PNC_E_NO_HIT);
    ck_assert_ptr_nonnull(strstr(err, "has no depth"));
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(ray_through_a_depth_hole_takes_the_object_in_the_cone)
{
    static scene sc;
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    int cu, cv;
    /* Where the ray meets the ball (radius 0.12 m), a hole of 3 pixels
     * (3.4 cm at 1.7 m), wider than a 2 cm cylinder around the ray and
     * narrower than the 8 degree cone at the ball's 0.4 m from the hand;
     * nothing behind. */
    double oc[3] = { sc.tip[0] - ball[0], sc.tip[1] - ball[1], sc.tip[2] - ball[2] };
    double b = oc[0] * sc.dir[0] + oc[1] * sc.dir[1] + oc[2] * sc.dir[2];
    double c = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - 0.12 * 0.12;
    double lam = -b - sqrt(b * b - c), at[3];
    lin(at, sc.tip, lam, sc.dir);
    punch_hole(&sc, at, 3, 1, &cu, &cv);
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ELBOW_WRIST;
    P.target.ray_radius_m = 0.02;
    target_result r;
    pipeline *pl;
    int rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_OK);
    ck_assert_int_eq(r.snapped, 1);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_OBJECT);
    ck_assert_double_gt(r.snap_deg, 0.0);
    ck_assert_double_le(r.snap_deg, P.target.miss_cone_deg);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    pipeline_destroy(pl);
    /* Without the cone the ray meets nothing. */
    P.target.miss_cone_deg = 0;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_E_NO_HIT);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(arm_never_selected_in_any_direction)
{
    /* Point at 40 places over the scene: the result is the ball, the
     * wall (refused as background) or nothing — never the person. */
    static scene sc;
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ELBOW_WRIST;   /* this scene's arm is built for the thesis ray */
    int on_ball = 0, background = 0;
    for (int i = 0; i < 40; i++) {
        double t[3] = { 0.0 + 0.6 * (i % 8) / 7.0, -0.3 + 0.6 * (i / 8) / 4.0, 1.9 };
        build_scene(&sc, t);
        target_result r;
        pipeline *pl;
        int rc = run_target(&sc, &P, &r, &pl);
        if (rc == 0) {
            ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
            ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_BODY), 0);
            ck_assert_int_ne(sc.mat[r.hit_v * W + r.hit_u], M_ARM);
            on_ball += sc.mat[r.hit_v * W + r.hit_u] == M_OBJECT;
        } else {
            ck_assert_msg(rc == PNC_E_BACKGROUND || rc == PNC_E_NO_HIT, "rc %d", rc);
            background += rc == PNC_E_BACKGROUND;
        }
        pipeline_destroy(pl);
        frame_destroy(sc.f);
    }
    ck_assert_int_gt(on_ball, 0);
    ck_assert_int_gt(background, 0);
}
END_TEST

START_TEST(tracking_failures_and_fallback)
{
    static scene sc;
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ELBOW_WRIST;   /* this scene's arm is built for the thesis ray */
    target_result r;
    pipeline *pl;
    char err[512];
    /* Elbow lost: the eye-finger ray takes over. */
    sc.f->skel.bodies[0].joints[SKEL_ELBOW_LEFT].tracking = SKEL_NOT_TRACKED;
    int rc = run_target(&sc, &P, &r, &pl);
    ck_assert_msg(rc == 0 || rc == PNC_E_BACKGROUND || rc == PNC_E_NO_HIT, "rc %d", rc);
    if (rc == 0) {
        ck_assert_int_eq(r.ray_kind, TARGET_RAY_EYE_FINGER);
        ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    }
    pipeline_destroy(pl);
    /* Elbow and head lost: no ray. */
    sc.f->skel.bodies[0].joints[SKEL_HEAD].tracking = SKEL_NOT_TRACKED;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_E_NO_ARM);
    ck_assert_int_eq(pipeline_target(pl, NULL, &r, err, sizeof err), PNC_E_NO_ARM);
    ck_assert_ptr_nonnull(strstr(err, "ElbowLeft"));
    pipeline_destroy(pl);
    /* Inferred joints are accepted by default, not with min_tracking 2. */
    sc.f->skel.bodies[0].joints[SKEL_HEAD].tracking = SKEL_INFERRED;
    sc.f->skel.bodies[0].joints[SKEL_ELBOW_LEFT].tracking = SKEL_INFERRED;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    pipeline_destroy(pl);
    P.target.min_tracking = 2;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_E_NO_ARM);
    pipeline_destroy(pl);
    /* No body; no skeleton at all. */
    P.target.min_tracking = 1;
    sc.f->skel.n_bodies = 0;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_E_NO_BODY);
    pipeline_destroy(pl);
    sc.f->has_skeleton = 0;
    rc = run_target(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, PNC_E_NO_BODY);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(body_model_geometry)
{
    static scene sc;
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    pnc_params P;
    params_default(&P);
    const skel_body *b = &sc.body;
    /* On the forearm, on the fingers past the tip, at the head: inside. */
    double p[3];
    lin(p, b->joints[SKEL_ELBOW_LEFT].cam, 0.13, sc.dir);
    ck_assert(target_inside_body(b, &P.target, p));
    lin(p, sc.tip, 0.03, sc.dir);
    ck_assert(target_inside_body(b, &P.target, p));
    ck_assert(target_inside_body(b, &P.target, b->joints[SKEL_HEAD].cam));
    /* On the ball, and 20 cm along the ray: outside. */
    ck_assert(!target_inside_body(b, &P.target, ball));
    lin(p, sc.tip, 0.2, sc.dir);
    ck_assert(!target_inside_body(b, &P.target, p));
    frame_destroy(sc.f);
}
END_TEST

/* A segment that joins the person's arm to the object (the hand on or
 * close by it: depth runs on through the contact) is cut down to its part
 * off the body that touches the hit, not rejected whole. The labels are
 * made by hand: the arm and the ball one segment, the body and the wall
 * their own. */
START_TEST(segment_joined_to_the_arm_is_cut_to_the_object)
{
    static scene sc;
    static int32_t labels[W * H];
    const double ball[3] = { 0.25, 0.10, 1.8 };
    build_scene(&sc, ball);
    long n_ball = 0, n_joined = 0;
    for (int i = 0; i < W * H; i++) {
        labels[i] = sc.mat[i] == M_OBJECT || sc.mat[i] == M_ARM ? 1 : sc.mat[i] == M_BODY ? 2 : 3;
        n_ball += sc.mat[i] == M_OBJECT && sc.f->depth_mm[i] > 0;
        n_joined += labels[i] == 1;
    }
    ck_assert_int_gt(n_ball, 100);
    pnc_params P;
    params_default(&P);
    P.target.ray = TARGET_RAY_ELBOW_WRIST;
    /* The wall is label 3: the support test by size must not take the
     * joined segment, and the arm's share of it decides. */
    P.target.body_segment_frac = 0.05;
    target_finder *t = target_create(W, H);
    ck_assert_ptr_nonnull(t);
    target_result r;
    char err[256];
    int rc = target_from_skeleton(t, sc.f, labels, NULL, &P.target, &r, err, sizeof err);
    ck_assert_msg(rc == PNC_OK, "%s", err);
    ck_assert_int_eq(r.segment, 1);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_OBJECT);
    /* Exactly the ball: every pixel of it (none lies in the body model,
     * 0.3 m past the fingertip) and none of the arm. */
    ck_assert_int_eq(r.split_px, n_ball);
    ck_assert_int_eq((long)r.n_raw, n_ball);
    for (size_t k = 0; k < r.n_raw; k++)
        ck_assert_int_eq(sc.mat[r.p_raw[k].v * W + r.p_raw[k].u], M_OBJECT);
    for (size_t k = 0; k < r.n_extended; k++)
        if (r.object[k] & 1)
            ck_assert_int_ne(sc.mat[r.p_extended[k].v * W + r.p_extended[k].u], M_ARM);

    /* Control: with the cut off, the joined segment is rejected whole. */
    P.target.body_split_min_px = 0;
    rc = target_from_skeleton(t, sc.f, labels, NULL, &P.target, &r, err, sizeof err);
    ck_assert(rc != PNC_OK || r.segment != 1);
    /* And a part smaller than body_split_min_px is the person's, rejected. */
    P.target.body_split_min_px = (int)n_ball + 1;
    rc = target_from_skeleton(t, sc.f, labels, NULL, &P.target, &r, err, sizeof err);
    ck_assert(rc != PNC_OK || r.segment != 1);
    ck_assert(n_joined > n_ball);
    target_destroy(t);
    frame_destroy(sc.f);
}
END_TEST

/* A piece of an object touching what it lies in with no depth step or
 * crease: a disc (label 1, radius 8 px) in a ring (label 2, 8-11 px) on a
 * flat wall (label 3) at one depth, every growth reaching object_max_m.
 * The object is then the disc and the pieces that lie wholly within
 * object_piece_scale x the disc's reach (8 px at fx 150 and 1 m: the ring
 * reaches 11/8 of it), never the wall; off, or with the ring reaching
 * out of the bound, the disc alone. */
START_TEST(leaked_growth_keeps_the_pieces_within_the_segment_reach)
{
    static int32_t labels[W * H];
    frame *f = frame_create();
    ck_assert_int_eq(frame_resize(f, W, H), 0);
    f->cam = (camera_intrinsics){ 150, 150, 100, 75, 0.001 };
    long n_disc = 0, n_ring = 0;
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            const int i = v * W + u, r2 = (u - 100) * (u - 100) + (v - 75) * (v - 75);
            f->depth_mm[i] = 1000.0f;
            labels[i] = r2 <= 64 ? 1 : r2 <= 121 ? 2 : 3;
            n_disc += labels[i] == 1;
            n_ring += labels[i] == 2;
        }
    pnc_params P;
    params_default(&P);
    P.target.support_fraction = 1;   /* the wall is not the table here: the labels are given */
    target_finder *t = target_create(W, H);
    ck_assert_ptr_nonnull(t);
    target_result r;
    char err[256];
    const double scales[4] = { 1.38, 1.37, 0, 1.6 };
    for (int pass = 0; pass < 4; pass++) {
        P.target.object_piece_scale = scales[pass];
        if (pass == 3)   /* the ring widened to 14 px: it reaches out of 1.6 x 8 px */
            for (int i = 0; i < W * H; i++) {
                const int u = i % W, v = i / W, r2 = (u - 100) * (u - 100) + (v - 75) * (v - 75);
                if (labels[i] == 3 && r2 <= 196) labels[i] = 2;
            }
        ck_assert_int_eq(target_from_pixel(t, f, labels, NULL, 100, 75, &P.target, &r, err, sizeof err), PNC_OK);
        ck_assert_int_eq(r.segment, 1);
        ck_assert_ptr_nonnull(r.object);
        long on[4] = { 0, 0, 0, 0 }, grown = 0, free_box = 0;
        for (size_t k = 0; k < r.n_extended; k++) {
            const target_point *tp = &r.p_extended[k];
            const int32_t l = labels[tp->v * W + tp->u];
            if (r.object[k] & 1) on[l]++;
            grown += (r.object[k] & 4) != 0;
            free_box += (r.object[k] & 2) != 0;
            ck_assert((r.object[k] & 4) == 0 || l == 2);   /* grown: off the segment */
        }
        ck_assert_int_eq(on[1], n_disc);
        ck_assert_int_eq(on[3], 0);
        ck_assert_int_eq(free_box, 0);   /* every growth leaked: no free box */
        if (pass == 0) {
            ck_assert_int_eq(r.object_tries, 3);
            ck_assert_int_eq(on[2], n_ring);
            ck_assert_int_eq(grown, n_ring);
            ck_assert_int_eq((long)r.n_object, n_disc + n_ring);
            ck_assert_int_eq(r.object_bbox[0], 89);
            ck_assert_int_eq(r.object_bbox[3], 86);
        } else {
            ck_assert_int_eq(r.object_tries, -1);
            ck_assert_int_eq(on[2], 0);
            ck_assert_int_eq(grown, 0);
            ck_assert_int_eq((long)r.n_object, n_disc);
        }
    }
    target_destroy(t);
    frame_destroy(f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("target");
    TCase *tc = tcase_create("target");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, every_click_target_selects_its_object);
    tcase_add_test(tc, click_failures);
    tcase_add_test(tc, pointing_selects_the_ball_not_the_arm);
    tcase_add_test(tc, arm_never_selected_in_any_direction);
    tcase_add_test(tc, click_in_a_depth_hole_takes_the_nearest_object_pixel);
    tcase_add_test(tc, ray_through_a_depth_hole_takes_the_object_in_the_cone);
    tcase_add_test(tc, tracking_failures_and_fallback);
    tcase_add_test(tc, body_model_geometry);
    tcase_add_test(tc, segment_joined_to_the_arm_is_cut_to_the_object);
    tcase_add_test(tc, leaked_growth_keeps_the_pieces_within_the_segment_reach);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

/* test_arm_depth.c — the arm_depth ray (perception_c/target/arm_depth.h): a
 * person's straight, tapered arm (capsules: upper arm, forearm, hand,
 * finger) and torso ray-cast into a depth image with Kinect-like depth
 * noise, the skeleton's joints deliberately off the arm. The axis of the
 * arm's depth points must be within a fraction of a degree of the true
 * one while the joints' line is off by degrees; the ray starts at the
 * fingertip; with no arm in the depth the joint ray is kept, with the
 * reason; an object under the finger is not taken for the arm, and one the
 * finger nearly touches is the target; and the
 * select rule picks the object on the ray, not one grazing its cylinder. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "perception_c/target/arm_depth.h"
#include "perception_c/input/frame.h"
#include "perception_c/pipeline/params.h"
#include "perception_c/pipeline/pipeline.h"
#include "perception_c/common/status.h"
#include "perception_c/target/target.h"

enum { W = 320, H = 240 };
enum { M_WALL, M_ARM, M_BODY, M_BALL1, M_BALL2, M_BOX, M_COUNT };
static const uint8_t colors[M_COUNT][3] = { { 128, 128, 120 }, { 225, 180, 150 }, { 40, 60, 170 },
                                            { 200, 30, 30 },   { 30, 160, 40 },   { 230, 200, 20 } };
#define MAX_PARTS 16

typedef struct {
    double a[3], b[3], r;   /* a capsule; a == b is a sphere */
    int mat;
} part;

typedef struct {
    frame *f;
    part parts[MAX_PARTS];
    int np;
    unsigned char mat[W * H];
    double shoulder[3], tip[3], axis[3];   /* the true arm */
    double finger_r;
} scene;

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void lin(double out[3], const double a[3], double t, const double d[3])
{
    for (int k = 0; k < 3; k++) out[k] = a[k] + t * d[k];
}

static double angle_deg(const double a[3], const double b[3])
{
    double c = dot3(a, b) / sqrt(dot3(a, a) * dot3(b, b));
    return acos(fmax(-1, fmin(1, c))) * 180.0 / M_PI;
}

/* Distance from q to the line through o along unit d. */
static double line_dist(const double q[3], const double o[3], const double d[3])
{
    double e[3] = { q[0] - o[0], q[1] - o[1], q[2] - o[2] }, s = dot3(e, d);
    return sqrt(fmax(0, dot3(e, e) - s * s));
}

static void add_part(scene *sc, const double a[3], const double b[3], double r, int mat)
{
    ck_assert_int_lt(sc->np, MAX_PARTS);
    part *p = &sc->parts[sc->np++];
    memcpy(p->a, a, sizeof p->a);
    memcpy(p->b, b, sizeof p->b);
    p->r = r;
    p->mat = mat;
}

static double ray_sphere(const double d[3], const double c[3], double r)
{
    double b = dot3(d, c), h = b * b - (dot3(c, c) - r * r);
    if (h < 0) return -1;
    double t = b - sqrt(h);
    return t > 0 ? t : -1;
}

/* The camera ray (origin 0, unit d) against a capsule: its side and both
 * end spheres; the nearest entry. */
static double ray_capsule(const double d[3], const part *p)
{
    double best = -1;
    double ba[3] = { p->b[0] - p->a[0], p->b[1] - p->a[1], p->b[2] - p->a[2] };
    double oa[3] = { -p->a[0], -p->a[1], -p->a[2] };
    double baba = dot3(ba, ba), bard = dot3(ba, d), baoa = dot3(ba, oa), rdoa = dot3(d, oa);
    double A = baba - bard * bard;
    if (baba > 0 && A > 1e-12) {
        double B = baba * rdoa - baoa * bard, C = baba * dot3(oa, oa) - baoa * baoa - p->r * p->r * baba;
        double h = B * B - A * C;
        if (h >= 0) {
            double t = (-B - sqrt(h)) / A, y = baoa + t * bard;
            if (t > 0 && y > 0 && y < baba) best = t;
        }
    }
    double t = ray_sphere(d, p->a, p->r);
    if (t > 0 && (best < 0 || t < best)) best = t;
    t = ray_sphere(d, p->b, p->r);
    if (t > 0 && (best < 0 || t < best)) best = t;
    return best;
}

/* Deterministic Gaussian (xorshift64* and Box-Muller). */
static double gauss(uint64_t *s)
{
    double u[2];
    for (int i = 0; i < 2; i++) {
        *s ^= *s >> 12;
        *s ^= *s << 25;
        *s ^= *s >> 27;
        u[i] = ((*s * 0x2545F4914F6CDD1DULL) >> 11) * (1.0 / 9007199254740992.0);
    }
    return sqrt(-2 * log(u[0] + 1e-300)) * cos(2 * M_PI * u[1]);
}

/* Kinect v2 at about 1.7 m: 1.5 mm of axial noise (docs/evaluation.md). */
#define DEPTH_NOISE_MM 1.5
#define WALL_Z_M 3.0

static void render(scene *sc)
{
    uint64_t seed = 0x9E3779B97F4A7C15ULL;
    for (int v = 0; v < H; v++)
        for (int u = 0; u < W; u++) {
            double d[3] = { (u - sc->f->cam.cx) / sc->f->cam.fx, (v - sc->f->cam.cy) / sc->f->cam.fy, 1 };
            double l = sqrt(dot3(d, d));
            for (int k = 0; k < 3; k++) d[k] /= l;
            double best = WALL_Z_M / d[2];
            int mat = M_WALL;
            for (int i = 0; i < sc->np; i++) {
                double t = ray_capsule(d, &sc->parts[i]);
                if (t > 0 && t < best) {
                    best = t;
                    mat = sc->parts[i].mat;
                }
            }
            size_t i = (size_t)v * W + u;
            sc->mat[i] = (unsigned char)mat;
            memcpy(sc->f->rgb + 3 * i, colors[mat], 3);
            sc->f->depth_mm[i] = (float)(best * d[2] * 1000.0 + DEPTH_NOISE_MM * gauss(&seed));
        }
}

static void set_joint(skel_body *b, int j, const double p[3])
{
    skel_joint *jt = &b->joints[j];
    memcpy(jt->cam, p, sizeof jt->cam);
    jt->kinect[0] = -p[0];
    jt->kinect[1] = -p[1];
    jt->kinect[2] = p[2];
    jt->tracking = SKEL_TRACKED;
}

/* Arm segment lengths and radii (m): upper arm, forearm, hand, finger. */
static const double seg_len[4] = { 0.30, 0.26, 0.08, 0.09 }, seg_r[4] = { 0.045, 0.037, 0.033, 0.020 };

/* The person: left shoulder at the image's left, the arm reaching down,
 * right and toward the camera; the torso, head and right arm to its
 * right. Joint offsets (m) are the skeleton's deliberate errors, per
 * joint along the arm: shoulder, elbow, wrist, hand, hand tip. */
static void build(scene *sc, const double offsets[5][3])
{
    memset(sc, 0, sizeof *sc);
    sc->f = frame_create();
    ck_assert_ptr_nonnull(sc->f);
    ck_assert_int_eq(frame_resize(sc->f, W, H), 0);
    sc->f->cam = (camera_intrinsics){ 280, 280, 160, 120, 0.001 };
    const double S[3] = { -0.35, -0.25, 1.9 }, aim[3] = { 0.15, 0.45, 1.2 };
    double u[3] = { aim[0] - S[0], aim[1] - S[1], aim[2] - S[2] }, l = sqrt(dot3(u, u));
    for (int k = 0; k < 3; k++) u[k] /= l;
    double J[5][3];
    memcpy(J[0], S, sizeof S);
    for (int i = 0; i < 4; i++) {
        lin(J[i + 1], J[i], seg_len[i], u);
        add_part(sc, J[i], J[i + 1], seg_r[i], M_ARM);
    }
    memcpy(sc->shoulder, S, sizeof S);
    memcpy(sc->tip, J[4], sizeof J[4]);
    memcpy(sc->axis, u, sizeof u);
    sc->finger_r = seg_r[3];
    const double spine_sh[3] = { S[0] + 0.18, S[1], 1.95 }, spine_base[3] = { S[0] + 0.18, 0.25, 1.95 },
                 spine_mid[3] = { S[0] + 0.18, 0.0, 1.95 }, neck[3] = { S[0] + 0.18, -0.3, 1.95 },
                 head[3] = { S[0] + 0.18, -0.42, 1.95 }, sh_r[3] = { S[0] + 0.36, S[1], 1.9 },
                 el_r[3] = { S[0] + 0.38, 0.05, 1.9 }, wr_r[3] = { S[0] + 0.38, 0.3, 1.85 },
                 ha_r[3] = { S[0] + 0.38, 0.36, 1.85 }, hip_l[3] = { S[0] + 0.08, 0.3, 1.95 },
                 hip_r[3] = { S[0] + 0.28, 0.3, 1.95 };
    add_part(sc, spine_base, spine_sh, 0.125, M_BODY);
    add_part(sc, head, head, 0.1, M_BODY);
    add_part(sc, sh_r, wr_r, 0.045, M_BODY);
    add_part(sc, spine_sh, sh_r, 0.055, M_BODY);

    skel_body *b = &sc->f->skel.bodies[0];
    memset(b, 0, sizeof *b);
    b->tracking = SKEL_TRACKED;
    const struct { int j; const double *p; } js[] = {
        { SKEL_SPINE_BASE, spine_base }, { SKEL_SPINE_MID, spine_mid }, { SKEL_NECK, neck },
        { SKEL_HEAD, head }, { SKEL_SHOULDER_RIGHT, sh_r }, { SKEL_ELBOW_RIGHT, el_r },
        { SKEL_WRIST_RIGHT, wr_r }, { SKEL_HAND_RIGHT, ha_r }, { SKEL_HAND_TIP_RIGHT, ha_r },
        { SKEL_THUMB_RIGHT, ha_r }, { SKEL_HIP_LEFT, hip_l }, { SKEL_HIP_RIGHT, hip_r },
        { SKEL_KNEE_LEFT, hip_l }, { SKEL_KNEE_RIGHT, hip_r }, { SKEL_ANKLE_LEFT, hip_l },
        { SKEL_ANKLE_RIGHT, hip_r }, { SKEL_FOOT_LEFT, hip_l }, { SKEL_FOOT_RIGHT, hip_r },
        { SKEL_SPINE_SHOULDER, spine_sh },
    };
    for (size_t i = 0; i < sizeof js / sizeof js[0]; i++) set_joint(b, js[i].j, js[i].p);
    static const int arm[5] = { SKEL_SHOULDER_LEFT, SKEL_ELBOW_LEFT, SKEL_WRIST_LEFT,
                                SKEL_HAND_LEFT, SKEL_HAND_TIP_LEFT };
    for (int i = 0; i < 5; i++) {
        double p[3];
        for (int k = 0; k < 3; k++) p[k] = J[i][k] + (offsets ? offsets[i][k] : 0);
        set_joint(b, arm[i], p);
    }
    set_joint(b, SKEL_THUMB_LEFT, b->joints[SKEL_HAND_LEFT].cam);
    sc->f->has_skeleton = 1;
    sc->f->skel.n_bodies = 1;
}

/* Skeleton errors of 2-5 cm, the size the Kinect's and the evaluation's
 * are (docs/evaluation.md: 15 mm per axis, hand tips 30 mm). */
static const double joint_errors[5][3] = {
    { 0.02, 0.0, -0.02 }, { 0.0, 0.03, 0.0 }, { -0.025, 0.0, 0.02 },
    { 0.03, 0.03, 0.0 }, { 0.05, -0.04, 0.03 },
};

static void joint_line(const skel_body *b, double d[3])
{
    const double *s = b->joints[SKEL_SHOULDER_LEFT].cam, *t = b->joints[SKEL_HAND_TIP_LEFT].cam;
    for (int k = 0; k < 3; k++) d[k] = t[k] - s[k];
}

static int run_pipeline(scene *sc, const pnc_params *P, target_result *r, pipeline **plo)
{
    char err[512];
    pipeline *pl = pipeline_create(P);
    ck_assert_ptr_nonnull(pl);
    ck_assert_int_eq(pipeline_segment(pl, sc->f, err, sizeof err), 0);
    int rc = pipeline_target(pl, NULL, r, err, sizeof err);
    *plo = pl;
    return rc;
}

/* The fingertip: the end of the finger's capsule along the axis. */
static void true_fingertip(const scene *sc, double p[3])
{
    lin(p, sc->tip, sc->finger_r, sc->axis);
}

START_TEST(depth_axis_is_the_arm_not_the_joints)
{
    static scene sc;
    build(&sc, joint_errors);
    render(&sc);
    pnc_params P;
    params_default(&P);
    ck_assert_int_eq(P.target.ray, TARGET_RAY_ARM_DEPTH);
    const skel_body *b = &sc.f->skel.bodies[0];
    double d0[3];
    joint_line(b, d0);
    arm_depth *a = arm_depth_create(W, H);
    arm_depth_fit fit;
    char why[256] = "";
    ck_assert_msg(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why) == PNC_OK,
                  "%s", why);
    /* Measured (the noise is seeded): 0.13 deg, origin 1.6 mm from the
     * fingertip and off the axis; the joints' shoulder-tip line is 4.7 deg
     * off, their least-squares line (ray = arm) 2.2 deg. */
    double tipp[3];
    true_fingertip(&sc, tipp);
    double e[3] = { fit.origin[0] - tipp[0], fit.origin[1] - tipp[1], fit.origin[2] - tipp[2] };
    ck_assert_double_lt(angle_deg(fit.dir, sc.axis), 0.3);
    ck_assert_double_lt(sqrt(dot3(e, e)), 0.006);
    ck_assert_double_lt(line_dist(fit.origin, sc.shoulder, sc.axis), 0.003);
    ck_assert_double_gt(angle_deg(d0, sc.axis), 3.0);
    ck_assert_double_gt(fit.length_m, 0.4);
    ck_assert_int_gt(fit.points, P.target.arm.min_points);

    /* Through the pipeline: the arm ray (joints) is degrees off, the
     * arm_depth ray is not, and it starts at the fingertip. */
    target_result r;
    pipeline *pl;
    run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_DEPTH);
    ck_assert_str_eq(r.ray_note, "");
    ck_assert_double_lt(angle_deg(r.ray_dir_cam, sc.axis), 0.3);
    pipeline_destroy(pl);
    P.target.ray = TARGET_RAY_ARM_FIT;
    run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_FIT);
    ck_assert_double_gt(angle_deg(r.ray_dir_cam, sc.axis), 1.5);
    pipeline_destroy(pl);

    /* Without the cross-sections' circles the points' own axis lies on the
     * near side of the arm (about 0.8 of its radius toward the camera), and
     * the taper tilts it. Measured: 19.5 mm off, 1.6 deg. */
    P.target.arm.section_fit = 0;
    ck_assert_int_eq(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why), PNC_OK);
    double off = line_dist(fit.origin, sc.shoulder, sc.axis);
    ck_assert_double_gt(off, 0.5 * sc.finger_r);
    ck_assert_double_lt(fit.origin[2], tipp[2]);   /* toward the camera */
    ck_assert_double_gt(angle_deg(fit.dir, sc.axis), 0.8);
    arm_depth_destroy(a);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(no_arm_in_the_depth_keeps_the_joint_ray)
{
    static scene sc;
    build(&sc, joint_errors);
    render(&sc);
    /* The arm occluded or out of the depth camera's range: no readings. */
    for (int i = 0; i < W * H; i++)
        if (sc.mat[i] == M_ARM) sc.f->depth_mm[i] = 0;
    pnc_params P;
    params_default(&P);
    const skel_body *b = &sc.f->skel.bodies[0];
    double d0[3];
    joint_line(b, d0);
    arm_depth *a = arm_depth_create(W, H);
    arm_depth_fit fit;
    char why[256] = "";
    ck_assert_int_eq(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why), PNC_E_NO_ARM);
    ck_assert_ptr_nonnull(strstr(why, "depth points"));
    target_result r;
    pipeline *pl;
    run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_FIT);
    ck_assert_ptr_nonnull(strstr(r.ray_note, "the arm joints' line"));
    pipeline_destroy(pl);

    /* A forearm only (the upper arm hidden): still fitted, still close. */
    render(&sc);
    for (int i = 0; i < W * H; i++) {
        if (sc.mat[i] != M_ARM) continue;
        double q[3], e[3];
        frame_backproject(sc.f, i % W, i / W, sc.f->depth_mm[i], q);
        for (int k = 0; k < 3; k++) e[k] = q[k] - sc.shoulder[k];
        if (dot3(e, sc.axis) < seg_len[0]) sc.f->depth_mm[i] = 0;
    }
    ck_assert_msg(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why) == PNC_OK,
                  "%s", why);
    ck_assert_double_lt(angle_deg(fit.dir, sc.axis), 1.0);
    /* Measured: 0.29 deg over 0.45 m. */
    ck_assert_double_lt(fit.length_m, seg_len[1] + seg_len[2] + seg_len[3] + sc.finger_r + 0.02);

    /* Too short a piece (the hand alone): refused. */
    P.target.arm.min_length_m = 0.5;
    ck_assert_int_eq(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why), PNC_E_NO_ARM);
    ck_assert_ptr_nonnull(strstr(why, "span"));
    /* An arm axis far from the joints' line: refused. */
    P.target.arm.min_length_m = 0.15;
    double bent[3] = { d0[0], d0[1] + 0.6, d0[2] };
    ck_assert_int_eq(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, bent, &fit, why, sizeof why), PNC_E_NO_ARM);
    ck_assert_ptr_nonnull(strstr(why, "from the joints'"));
    arm_depth_destroy(a);
    frame_destroy(sc.f);
}
END_TEST

#define OBJECT_R 0.07
#define OBJECT_JOINT_ERRORS 0.5
/* A ball a little wider than the finger (0.02). */
#define TOUCH_R 0.025
START_TEST(object_under_the_finger_is_not_the_arm)
{
    /* A ball 1 cm beyond the fingertip, wider than the finger: without the
     * taper rule the arm would run on into it. (With the full joint errors
     * the gather tube around the hand-tip joint holds only a sliver of the
     * ball, no wider than the finger's last section: then the origin can
     * move up to about 5 cm into an object the finger nearly touches.) */
    static scene sc;
    double errors[5][3];
    for (int j = 0; j < 5; j++)
        for (int k = 0; k < 3; k++) errors[j][k] = OBJECT_JOINT_ERRORS * joint_errors[j][k];
    build(&sc, errors);
    double c[3];
    lin(c, sc.tip, sc.finger_r + 0.01 + OBJECT_R, sc.axis);
    add_part(&sc, c, c, OBJECT_R, M_BOX);
    render(&sc);
    pnc_params P;
    params_default(&P);
    /* A gap wider than the 1 cm between finger and ball: the gap alone
     * does not end the arm, the taper rule does. */
    P.target.arm.gap_m = 0.05;
    const skel_body *b = &sc.f->skel.bodies[0];
    double d0[3], tipp[3];
    joint_line(b, d0);
    true_fingertip(&sc, tipp);
    arm_depth *a = arm_depth_create(W, H);
    arm_depth_fit fit;
    char why[256] = "";
    ck_assert_msg(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why) == PNC_OK,
                  "%s", why);
    double e[3] = { fit.origin[0] - tipp[0], fit.origin[1] - tipp[1], fit.origin[2] - tipp[2] };
    /* Measured: the origin 0.05 mm from the fingertip along the axis, 0.2 deg;
     * without the taper rule 75 mm into the ball. */
    ck_assert_double_lt(fabs(dot3(e, sc.axis)), 0.012);
    ck_assert_double_lt(angle_deg(fit.dir, sc.axis), 0.5);
    P.target.arm.taper_ratio = 0;
    ck_assert_int_eq(arm_depth_fit_ray(a, sc.f, NULL, b, &P.target, d0, &fit, why, sizeof why), PNC_OK);
    for (int k = 0; k < 3; k++) e[k] = fit.origin[k] - tipp[k];
    ck_assert_double_gt(dot3(e, sc.axis), 0.03);   /* control: the ball taken for the arm */
    arm_depth_destroy(a);
    frame_destroy(sc.f);
}
END_TEST

static long seg_pixels(const scene *sc, const pipeline *pl, int seg, int mat)
{
    const int32_t *l = pipeline_labels(pl);
    long n = 0;
    for (int i = 0; i < W * H; i++) n += l[i] == seg && sc->mat[i] == mat;
    return n;
}

START_TEST(select_takes_the_ball_on_the_ray)
{
    /* Ball 1 on the ray 30 cm past the fingertip; ball 2 nearer (15 cm),
     * its surface 3.5 cm beside the ray: inside the 5 cm cylinder. */
    static scene sc;
    build(&sc, joint_errors);
    double c1[3], c2[3], side[3] = { 0, 0, 1 };
    double s = dot3(side, sc.axis);
    for (int k = 0; k < 3; k++) side[k] -= s * sc.axis[k];
    double l = sqrt(dot3(side, side));
    for (int k = 0; k < 3; k++) side[k] /= l;
    lin(c1, sc.tip, 0.30, sc.axis);
    lin(c2, sc.tip, 0.15, sc.axis);
    lin(c2, c2, 0.035 + 0.04, side);
    add_part(&sc, c1, c1, 0.05, M_BALL1);
    add_part(&sc, c2, c2, 0.04, M_BALL2);
    render(&sc);
    pnc_params P;
    params_default(&P);
    ck_assert_int_eq(P.target.select, TARGET_SELECT_ANGLE);
    target_result r;
    pipeline *pl;
    int rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_DEPTH);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_BALL1);
    ck_assert_int_gt(seg_pixels(&sc, pl, r.segment, M_BALL1), 0);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    pipeline_destroy(pl);
    /* The thesis's rule, nearest the fingertip in the cylinder: ball 2. */
    P.target.select = TARGET_SELECT_NEAREST;
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_BALL2);
    pipeline_destroy(pl);
    /* A ball in front of ball 1 on the ray itself is the first surface:
     * the select cone keeps the nearest, not the smallest angle. */
    double c3[3];
    lin(c3, sc.tip, 0.16, sc.axis);
    lin(c3, c3, 0.01, side);
    sc.parts[sc.np - 1].a[0] = sc.parts[sc.np - 1].b[0] = c3[0];
    sc.parts[sc.np - 1].a[1] = sc.parts[sc.np - 1].b[1] = c3[1];
    sc.parts[sc.np - 1].a[2] = sc.parts[sc.np - 1].b[2] = c3[2];
    render(&sc);
    P.target.select = TARGET_SELECT_ANGLE;
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_BALL2);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

/* A ball the finger nearly touches (5 mm past the fingertip) lies in the
 * capsules of the hand's joints (9 cm) and the hand-tip sphere (7 cm),
 * and, at 1.25 x the finger's width, under the taper rule's 1.5: the arm's
 * points run on through it and the arm_depth origin lies 5.5 cm past the
 * fingertip (measured), the ball behind the ray's start. The ball's own
 * segment at the arm's end is cut off (tip_trim_max_m: the origin moves
 * back 2.5 cm, measured) and, past the measured end of the arm, the
 * pointing arm's model does not exclude (tip_free_past_m): the ball is the
 * target, with no pixel of the arm. Without either, the ray finds only
 * the wall. */
START_TEST(ball_the_finger_nearly_touches_is_the_target)
{
    static scene sc;
    build(&sc, NULL);
    double c[3];
    lin(c, sc.tip, sc.finger_r + 0.005 + TOUCH_R, sc.axis);
    add_part(&sc, c, c, TOUCH_R, M_BALL1);
    render(&sc);
    pnc_params P;
    params_default(&P);
    target_result r;
    pipeline *pl;
    int rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_DEPTH);
    ck_assert_double_gt(r.tip_trim_m, 0.01);
    ck_assert_double_lt(r.tip_trim_m, P.target.tip_trim_max_m);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_BALL1);
    ck_assert_int_gt(seg_pixels(&sc, pl, r.segment, M_BALL1), 0);
    ck_assert_int_eq(seg_pixels(&sc, pl, r.segment, M_ARM), 0);
    for (size_t k = 0; k < r.n_raw; k++) ck_assert_int_ne(sc.mat[r.p_raw[k].v * W + r.p_raw[k].u], M_ARM);
    pipeline_destroy(pl);
    /* Controls: the arm's end not cut; the whole body model everywhere. */
    P.target.tip_trim_max_m = 0;
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_double_eq(r.tip_trim_m, 0);
    ck_assert(rc != 0 || sc.mat[r.hit_v * W + r.hit_u] != M_BALL1);
    pipeline_destroy(pl);
    params_default(&P);
    P.target.tip_free_past_m = -1;
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert(rc != 0 || sc.mat[r.hit_v * W + r.hit_u] != M_BALL1);
    pipeline_destroy(pl);
    /* And the arm's measured end more than tip_short_max_m short of the
     * HandTipLeft joint (an arm cut short: the hand beyond stays the
     * person's): the joint moved along the axis, the fit and the cut are
     * as before, the model is whole. */
    params_default(&P);
    lin(sc.f->skel.bodies[0].joints[SKEL_HAND_TIP_LEFT].cam, sc.tip, P.target.tip_short_max_m + 0.05, sc.axis);
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_DEPTH);
    ck_assert_double_gt(r.tip_trim_m, 0.01);
    ck_assert(rc != 0 || sc.mat[r.hit_v * W + r.hit_u] != M_BALL1);
    pipeline_destroy(pl);
    P.target.tip_short_max_m = 1;   /* control: the same frame with the guard off */
    rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_int_eq(rc, 0);
    ck_assert_int_eq(sc.mat[r.hit_v * W + r.hit_u], M_BALL1);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(arm_never_selected_pointing_anywhere)
{
    /* The arm_depth ray's origin sits at the fingertip; pointing past
     * everything, the result is background or nothing, never the person. */
    static scene sc;
    build(&sc, joint_errors);
    render(&sc);
    pnc_params P;
    params_default(&P);
    target_result r;
    pipeline *pl;
    int rc = run_pipeline(&sc, &P, &r, &pl);
    ck_assert_msg(rc == PNC_E_BACKGROUND || rc == PNC_E_NO_HIT, "rc %d", rc);
    ck_assert_int_eq(r.ray_kind, TARGET_RAY_ARM_DEPTH);
    pipeline_destroy(pl);
    frame_destroy(sc.f);
}
END_TEST

START_TEST(principal_axis_of_a_needle)
{
    /* Exact: a diagonal scatter; from a start near the answer and from
     * the opposite side, which the result keeps. */
    const double C[3][3] = { { 1, 0, 0 }, { 0, 100, 0 }, { 0, 0, 2 } };
    double x[3] = { 0.1, 1, 0.1 };
    ck_assert_int_eq(arm_principal_axis(C, x), 0);
    ck_assert_double_eq_tol(x[1], 1, 1e-9);
    double y[3] = { 0.3, -1, 0.2 };
    ck_assert_int_eq(arm_principal_axis(C, y), 0);
    ck_assert_double_eq_tol(y[1], -1, 1e-9);
    const double Z[3][3] = { { 0 } };
    double z[3] = { 1, 0, 0 };
    ck_assert_int_eq(arm_principal_axis(Z, z), -1);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("arm_depth");
    TCase *tc = tcase_create("arm_depth");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, principal_axis_of_a_needle);
    tcase_add_test(tc, depth_axis_is_the_arm_not_the_joints);
    tcase_add_test(tc, no_arm_in_the_depth_keeps_the_joint_ray);
    tcase_add_test(tc, object_under_the_finger_is_not_the_arm);
    tcase_add_test(tc, select_takes_the_ball_on_the_ray);
    tcase_add_test(tc, arm_never_selected_pointing_anywhere);
    tcase_add_test(tc, ball_the_finger_nearly_touches_is_the_target);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

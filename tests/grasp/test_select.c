/* test_select.c — the whole grasp path on analytic scenes: a box's top
 * gives the face centre and a vertical axis, a tilted face its tilt, and
 * each check (seal, angle, reach, collision, forbidden spot) rejects the
 * candidate it should, after which the next one is taken. */
#include "perception_c/grasp/grasp.h"
#include "tests/grasp/synth.h"

#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { CAP = 80000 };

typedef struct {
    rigid3 T;
    synth_cloud raw, ext, obst;
    grasp_params p;
    grasp_ctx *g;
    grasp_result r;
    grasp_input in;
    float support[4];   /* the support plane handed over, camera frame (support_cam) */
    uint64_t rng;
} scene;

static void scene_init(scene *s)
{
    memset(s, 0, sizeof *s);
    rigid3_thesis_default(&s->T);
    synth_init(&s->raw, CAP);
    synth_init(&s->ext, CAP);
    synth_init(&s->obst, CAP);
    grasp_params_default(&s->p);
    /* The synthetic box sits 1 m out, beyond the robot's own workspace
     * box (0.95 m, rapid/PncConfig.sys): these tests are about the grasp
     * logic, not the cell, so the box is widened to hold it. */
    s->p.suction.reach.ws_max_m[0] = 1.20;
    s->g = grasp_ctx_create(CAP);
    s->rng = 17;
    ck_assert_ptr_nonnull(s->g);
}

static void scene_free(scene *s)
{
    grasp_ctx_destroy(s->g);
    synth_free(&s->raw);
    synth_free(&s->ext);
    synth_free(&s->obst);
}

/* A 12 x 12 x 8 cm box centred at (1.0, 0) on a table at z = 0, 3 mm
 * grid, sigma_m noise; raw is the box, ext the box and the table around. */
static const double BOX_LO[3] = { 0.94, -0.06, 0.0 }, BOX_HI[3] = { 1.06, 0.06, 0.08 };

static void scene_box(scene *s, double sigma)
{
    synth_box_visible(&s->raw, BOX_LO, BOX_HI, 0.003, sigma, &s->rng);
    memcpy(s->ext.p, s->raw.p, (size_t)s->raw.n * sizeof s->raw.p[0]);
    s->ext.n = s->raw.n;
    double to[3] = { 0.90, -0.10, 0.0 }, tu[3] = { 0.20, 0, 0 }, tv[3] = { 0, 0.20, 0 };
    synth_rect(&s->ext, to, tu, tv, 0.003, sigma, &s->rng);
}

static int scene_run(scene *s)
{
    synth_cloud *c[3] = { &s->raw, &s->ext, &s->obst };
    for (int i = 0; i < 3; i++)
        synth_to_camera(&s->T, c[i], 0);
    s->in.raw = (const float (*)[3])s->raw.p;
    s->in.n_raw = s->raw.n;
    s->in.ext = (const float (*)[3])s->ext.p;
    s->in.n_ext = s->ext.n;
    s->in.obstacles = (const float (*)[3])s->obst.p;
    s->in.n_obstacles = s->obst.n;
    int rc = grasp_run(s->g, &s->p, &s->T, &s->in, &s->r);
    /* Back to the robot frame, so a second run sees the same scene. */
    for (int i = 0; i < 3; i++) {
        rigid3_apply(&s->T, (const float (*)[3])c[i]->p, c[i]->n, c[i]->p);
    }
    return rc;
}

static const double UP[3] = { 0, 0, 1 };

static void assert_pose_consistent(const grasp_result *r)
{
    double l = sqrt(r->quat[0] * r->quat[0] + r->quat[1] * r->quat[1] + r->quat[2] * r->quat[2] +
                    r->quat[3] * r->quat[3]);
    ck_assert_double_eq_tol(l, 1.0, 1e-6);
    ck_assert(r->quat[0] >= 0.0);
    /* The approach point lies out along the normal. */
    for (int a = 0; a < 3; a++)
        ck_assert_float_eq_tol(r->approach_m[a], r->contact_m[a] + 0.05f * r->normal[a], 1e-5f);
}

START_TEST(test_box_top_face_centre)
{
    for (int variant = 0; variant < 2; variant++) {
        scene s;
        scene_init(&s);
        scene_box(&s, variant ? 0.0005 : 0.0);
        ck_assert_int_eq(scene_run(&s), PNC_OK);
        const grasp_result *r = &s.r;
        /* On the top face, at its centre within one grid step (plus the
         * bbox centre's offset from the visible cloud), axis vertical. */
        ck_assert_float_eq_tol(r->contact_m[2], 0.08f, variant ? 0.002f : 1e-5f);
        ck_assert_float_eq_tol(r->contact_m[0], 1.0f, 0.006f);
        ck_assert_float_eq_tol(r->contact_m[1], 0.0f, 0.006f);
        /* 0.5 mm noise on a 3 mm grid: the seated plane over the 13 mm
         * lip disc (about 60 points) has a 1-sigma error near 0.6 degree. */
        double tilt = synth_angle_deg(r->normal, UP);
        ck_assert_msg(tilt < (variant ? 2.0 : 1e-3), "tilt %.4f deg", tilt);
        assert_pose_consistent(r);
        /* Straight down: q = (0, 0, 1, 0). (Off vertical, the thesis's
         * alpha = atan2 of the tiny horizontal part turns the tool about
         * its own axis; harmless for a round cup.) */
        if (!variant) {
            ck_assert_double_eq_tol(r->quat[0], 0.0, 1e-4);
            ck_assert_double_eq_tol(r->quat[2], 1.0, 1e-6);
        }
        ck_assert_int_eq(r->n_tried, 1);
        scene_free(&s);
    }
}
END_TEST

START_TEST(test_tilted_face_gives_tilt)
{
    /* A 16 cm square face tilted 30 degrees about robot Y, facing the
     * camera (toward -X) and up; its outward normal is (-sin, 0, cos). */
    for (int variant = 0; variant < 2; variant++) {
        scene s;
        scene_init(&s);
        double a = 30.0 * M_PI / 180.0;
        double o[3] = { 0.92, -0.08, 0.05 }, u[3] = { 0, 0.16, 0 },
               v[3] = { 0.16 * cos(a), 0, 0.16 * sin(a) };
        synth_rect(&s.raw, o, v, u, 0.003, variant ? 0.0005 : 0.0, &s.rng);
        memcpy(s.ext.p, s.raw.p, (size_t)s.raw.n * sizeof s.raw.p[0]);
        s.ext.n = s.raw.n;
        ck_assert_int_eq(scene_run(&s), PNC_OK);
        double want[3] = { -sin(a), 0, cos(a) };
        double err = synth_angle_deg(s.r.normal, want);
        ck_assert_msg(err < (variant ? 2.0 : 1e-3), "normal error %.4f deg", err);
        assert_pose_consistent(&s.r);
        /* The contact is on the face near its centre. */
        double c[3] = { o[0] + 0.5 * v[0], 0.0, o[2] + 0.5 * v[2] };
        double d = 0;
        for (int k = 0; k < 3; k++)
            d += (s.r.contact_m[k] - c[k]) * (s.r.contact_m[k] - c[k]);
        ck_assert_msg(sqrt(d) < 0.01, "contact %.4f m from the face centre", sqrt(d));
        scene_free(&s);
    }
}
END_TEST

/* Runs the box scene with and without a check; returns the first pick. */
static void first_pick(float out[3])
{
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    memcpy(out, s.r.contact_m, 3 * sizeof(float));
    scene_free(&s);
}

static float dist3(const float a[3], const float b[3])
{
    float d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
    return sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

START_TEST(test_forbid_takes_next)
{
    float first[3];
    first_pick(first);
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    grasp_forbid fb = { { first[0], first[1], first[2] }, 0.02f };
    s.in.forbid = &fb;
    s.in.n_forbid = 1;
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_FORBIDDEN], 1);
    ck_assert_int_eq(s.r.rejected[0].reason, GRASP_REJ_FORBIDDEN);
    ck_assert_float_gt(dist3(s.r.contact_m, first), 0.02f);
    ck_assert_float_eq_tol(s.r.contact_m[2], 0.08f, 1e-5f);   /* still the top face */
    ck_assert_int_eq(s.r.n_tried, s.r.n_rejected[GRASP_REJ_FORBIDDEN] + 1);
    scene_free(&s);
}
END_TEST

START_TEST(test_seal_rejects_groove)
{
    /* An 8 mm wide, 6 mm deep groove across the top face through its
     * centre (along X, |y| <= 4 mm): the normals at its floor are still
     * vertical, but the cup's ring crosses it. */
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    for (synth_cloud *c = &s.raw; c; c = (c == &s.raw ? &s.ext : NULL))
        for (int i = 0; i < c->n; i++)
            if (c->p[i][2] > 0.079f && fabsf(c->p[i][1]) <= 0.0041f)
                c->p[i][2] = 0.074f;
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_SEAL], 1);
    ck_assert_int_eq(s.r.rejected[0].reason, GRASP_REJ_SEAL);
    /* The chosen lip (radius R_g = 1 cm) clears the groove to within the
     * sampling: two 3 mm grid steps. */
    ck_assert_float_ge(fabsf(s.r.contact_m[1]) - 0.0041f, 0.01f - 0.006f);
    ck_assert_float_eq_tol(s.r.contact_m[2], 0.08f, 1e-4f);
    ck_assert_float_ge(s.r.seal_coverage, 0.75f);
    /* Without the seal check the groove's edge is picked. */
    scene t;
    scene_init(&t);
    scene_box(&t, 0.0);
    for (synth_cloud *c = &t.raw; c; c = (c == &t.raw ? &t.ext : NULL))
        for (int i = 0; i < c->n; i++)
            if (c->p[i][2] > 0.079f && fabsf(c->p[i][1]) <= 0.0041f)
                c->p[i][2] = 0.074f;
    t.p.suction.seal.check = 0;
    ck_assert_int_eq(scene_run(&t), PNC_OK);
    ck_assert_float_lt(fabsf(t.r.contact_m[1]) - 0.004f, 0.7f * 0.01f);
    scene_free(&t);
    scene_free(&s);
}
END_TEST

START_TEST(test_angle_limit_takes_flat_face)
{
    /* A large face tilted 50 degrees (most of the points: the centroid is
     * on it) and a small flat one beside it. */
    scene s;
    scene_init(&s);
    double a = 50.0 * M_PI / 180.0;
    double o[3] = { 0.92, -0.08, 0.05 }, u[3] = { 0, 0.16, 0 },
           v[3] = { 0.16 * cos(a), 0, 0.16 * sin(a) };
    synth_rect(&s.raw, o, v, u, 0.003, 0.0, &s.rng);
    double fo[3] = { 0.95, 0.14, 0.03 }, fu[3] = { 0.06, 0, 0 }, fv[3] = { 0, 0.06, 0 };
    synth_rect(&s.raw, fo, fu, fv, 0.003, 0.0, &s.rng);
    memcpy(s.ext.p, s.raw.p, (size_t)s.raw.n * sizeof s.raw.p[0]);
    s.ext.n = s.raw.n;
    s.p.suction.select.centre = GRASP_CENTRE_CENTROID;
    s.p.suction.angle.max_tilt_deg = 40.0f;
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_ANGLE], 1);
    ck_assert_int_eq(s.r.rejected[0].reason, GRASP_REJ_ANGLE);
    ck_assert_float_eq_tol(s.r.rejected[0].value, 50.0f, 0.5f);
    ck_assert(synth_angle_deg(s.r.normal, UP) < 1e-3);
    ck_assert_float_eq_tol(s.r.contact_m[2], 0.03f, 1e-5f);
    scene_free(&s);
}
END_TEST

START_TEST(test_reach_takes_next)
{
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    s.p.suction.reach.ws_min_m[0] = 1.02f;   /* the near half of the box is out of reach */
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_REACH], 1);
    ck_assert_int_eq(s.r.rejected[0].reason, GRASP_REJ_REACH);
    ck_assert_float_ge(s.r.contact_m[0], 1.02f);
    ck_assert_float_ge(s.r.approach_m[0], 1.02f);
    /* --ignore-reach skips it. */
    scene t;
    scene_init(&t);
    scene_box(&t, 0.0);
    t.p.suction.reach.ws_min_m[0] = 1.02f;
    t.in.ignore_reach = 1;
    ck_assert_int_eq(scene_run(&t), PNC_OK);
    ck_assert_int_eq(t.r.n_rejected[GRASP_REJ_REACH], 0);
    ck_assert_float_lt(t.r.contact_m[0], 1.02f);
    /* The reach sphere too. */
    scene u;
    scene_init(&u);
    scene_box(&u, 0.0);
    u.p.suction.reach.max_m = 0.5f;
    ck_assert_int_eq(scene_run(&u), PNC_E_NO_GRASP);
    ck_assert_int_gt(u.r.n_rejected[GRASP_REJ_REACH], 0);
    ck_assert_int_eq(u.r.n_rejected[GRASP_REJ_COLLISION], 0);
    scene_free(&u);
    scene_free(&t);
    scene_free(&s);
}
END_TEST

START_TEST(test_collision_takes_next)
{
    /* A thin pole beside the box, taller than the tool's reach over it,
     * 3.5 cm from the face centre: a cup at the centre hits it with the
     * tool body (radius 3 cm + 2 mm margin). */
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    for (int k = 0; k < 100; k++) {
        float *q = s.obst.p[s.obst.n++];
        q[0] = 1.0f; q[1] = 0.035f; q[2] = 0.09f + 0.003f * (float)k;
    }
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_COLLISION], 1);
    ck_assert_int_eq(s.r.rejected[0].reason, GRASP_REJ_COLLISION);
    /* Clear of the pole by the tool radius and margin. */
    float dy = s.r.contact_m[1] - 0.035f, dx = s.r.contact_m[0] - 1.0f;
    ck_assert_float_ge(sqrtf(dx * dx + dy * dy), 0.032f);
    ck_assert_float_eq_tol(s.r.contact_m[2], 0.08f, 1e-5f);
    scene_free(&s);
}
END_TEST

START_TEST(test_table_slab_collision)
{
    /* A face tilted 80 degrees standing on the table, 5 cm tall: with the
     * angle limit off, a 4 cm tool body sweeping along the normal near the
     * face's middle dips into the table, so the grasp moves up the face. */
    scene s;
    scene_init(&s);
    double a = 80.0 * M_PI / 180.0;
    double o[3] = { 0.95, -0.06, 0.0 }, u[3] = { 0, 0.12, 0 },
           v[3] = { 0.05 * cos(a), 0, 0.05 * sin(a) };
    synth_rect(&s.raw, o, v, u, 0.003, 0.0, &s.rng);
    memcpy(s.ext.p, s.raw.p, (size_t)s.raw.n * sizeof s.raw.p[0]);
    s.ext.n = s.raw.n;
    double to[3] = { 0.85, -0.15, 0.0 }, tu[3] = { 0.08, 0, 0 }, tv[3] = { 0, 0.30, 0 };
    synth_rect(&s.ext, to, tu, tv, 0.003, 0.0, &s.rng);
    s.p.suction.angle.check = 0;
    s.p.suction.select.centre = GRASP_CENTRE_CENTROID;
    s.p.suction.tool.tool_radius_m = 0.04;
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert(s.r.have_plane);
    ck_assert_float_eq_tol(s.r.plane_robot[2], 1.0f, 1e-3f);
    ck_assert_float_eq_tol(s.r.plane_robot[3], 0.0f, 1e-3f);
    ck_assert_int_ge(s.r.n_rejected[GRASP_REJ_COLLISION], 1);
    ck_assert_int_eq((int)s.r.rejected[0].value, 2);   /* COLLIDE_TABLE */
    /* The lowest rim point of the cup and of the tool stay above z = 0. */
    float nz = s.r.normal[2], horiz = sqrtf(1.0f - nz * nz);
    float cup_low = s.r.contact_m[2] + 0.008f * nz - (0.01f + 0.002f) * horiz;
    float tool_low = s.r.contact_m[2] + 0.04f * nz - (0.04f + 0.002f) * horiz;
    ck_assert_float_ge(cup_low, 0.0f);
    ck_assert_float_ge(tool_low, 0.0f);
    /* ...and the rejected first candidate's tool did not. */
    const grasp_rejected *rj = &s.r.rejected[0];
    float rz = rj->n[2], rh = sqrtf(1.0f - rz * rz);
    ck_assert_float_lt(rj->p_m[2] + 0.04f * rz - (0.04f + 0.002f) * rh, 0.0f);
    scene_free(&s);
}
END_TEST

START_TEST(test_improper_calibration_refused)
{
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    /* Equation 25 as printed (E1). */
    const double eq25[9] = { 0, 0.6691, 0.7431, -1, 0, 0, 0, 0.7431, -0.6691 };
    memcpy(s.T.R, eq25, sizeof eq25);
    s.in.raw = (const float (*)[3])s.raw.p;
    s.in.n_raw = s.raw.n;
    s.in.ext = (const float (*)[3])s.ext.p;
    s.in.n_ext = s.ext.n;
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_CONFIG);
    ck_assert_ptr_nonnull(strstr(s.r.err, "calibration"));
    scene_free(&s);
}
END_TEST

START_TEST(test_bad_input_refused)
{
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0);
    s.in.raw = (const float (*)[3])s.raw.p;
    s.in.n_raw = s.raw.n;
    s.in.ext = (const float (*)[3])s.ext.p;
    s.in.n_ext = s.ext.n;
    s.ext.p[5][1] = NAN;
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_INTERNAL);
    ck_assert_ptr_nonnull(strstr(s.r.err, "P_extended: point 5"));
    s.ext.p[5][1] = 0.0f;
    s.in.n_ext = CAP + 1;
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_INTERNAL);
    s.in.n_ext = s.ext.n;
    s.p.normals.k = 1000;
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_CONFIG);
    ck_assert_ptr_nonnull(strstr(s.r.err, "[normals] k:"));
    /* The message names the key of the parameters file. */
    s.p.normals.k = 16;
    s.p.suction.tool.cup_radius_m = 0.5;
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_CONFIG);
    ck_assert_ptr_nonnull(strstr(s.r.err, "[grasp] cup_radius_m:"));
    s.in.n_raw = 0;
    grasp_params_default(&s.p);
    ck_assert_int_eq(grasp_run(s.g, &s.p, &s.T, &s.in, &s.r), PNC_E_INTERNAL);
    scene_free(&s);
}
END_TEST

/* The table z = 0 in the camera frame of T, toward the camera (the
 * support plane a calibrated frame hands the grasp). */
static void support_plane_cam(const rigid3 *T, float out[4])
{
    for (int a = 0; a < 3; a++)
        out[a] = (float)T->R[6 + a];
    out[3] = (float)T->t[2];
}

/* The box (sigma_m noise) with the table handed over as the support
 * plane, as a calibrated frame's is, the level top on or off; the
 * grasp's status. */
static int run_box_on_support(scene *s, double sigma_m, int level_on)
{
    scene_init(s);
    scene_box(s, sigma_m);
    support_plane_cam(&s->T, s->support);
    s->in.support_cam = s->support;
    if (!level_on)
        s->p.suction.select.level_noise_ratio = 0.0;
    return scene_run(s);
}

/* The range model's sigma (seal_noise_per_m2 x range^2) at the box's top centre. */
static double model_sigma_at_top(const scene *s)
{
    double d[3] = { 1.0 - s->T.t[0], 0.0 - s->T.t[1], BOX_HI[2] - s->T.t[2] };
    return s->p.suction.seal.noise_per_m2 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

START_TEST(test_level_top_on_noisy_box)
{
    /* A black box's cloud: 4 mm of noise, 5.5 x the range model's sigma
     * at 1.3 m (pnc-eval's black objects measure 2.2-4.8). The level top
     * puts the cup on the top face along the plane's normal; without it
     * (the control) the fits' axis carries the noise. */
    const double sigma = 0.004;
    for (int on = 0; on < 2; on++) {
        scene s;
        ck_assert_int_eq(run_box_on_support(&s, sigma, on), PNC_OK);
        const grasp_result *r = &s.r;
        /* The measure sees less than the noise: each point's normal is
         * fitted to its noisy neighbours and leans toward it, and the
         * filters drop the farthest points (measured: 0.59 of sigma at 3
         * mm, 0.57 at 4 mm). */
        double expect = 0.58 * sigma / model_sigma_at_top(&s);
        ck_assert_msg(fabs(r->cloud_noise_ratio - expect) < 0.1 * expect, "noise ratio %.3f, expected %.3f",
                      (double)r->cloud_noise_ratio, expect);
        double tilt = synth_angle_deg(r->normal, UP);
        if (on) {
            ck_assert_msg(tilt < 1e-3, "tilt %.5f deg", tilt);
            ck_assert_float_eq_tol(r->contact_m[2], 0.08f, (float)(3.0 * sigma));
            ck_assert_float_eq_tol(r->contact_m[0], 1.0f, 0.02f);
            ck_assert_float_eq_tol(r->contact_m[1], 0.0f, 0.02f);
            ck_assert_int_eq(r->n_tried, 1);
        } else {
            ck_assert_msg(tilt > 3.0, "tilt %.4f deg: the control should carry the noise (6.1 measured)", tilt);
        }
        assert_pose_consistent(r);
        scene_free(&s);
    }
}
END_TEST

START_TEST(test_level_top_not_on_quiet_box)
{
    /* 0.5 mm of noise, under the range model's sigma: the gate stays shut
     * and the pose is the one the level top's absence gives, bit for bit. */
    grasp_result res[2];
    for (int on = 0; on < 2; on++) {
        scene s;
        ck_assert_int_eq(run_box_on_support(&s, 0.0005, on), PNC_OK);
        if (on)
            ck_assert_msg(s.r.cloud_noise_ratio > 0.0f && s.r.cloud_noise_ratio < s.p.suction.select.level_noise_ratio,
                          "noise ratio %.3f", (double)s.r.cloud_noise_ratio);
        res[on] = s.r;
        scene_free(&s);
    }
    for (int a = 0; a < 3; a++) {
        ck_assert_float_eq(res[0].contact_m[a], res[1].contact_m[a]);
        ck_assert_float_eq(res[0].normal[a], res[1].normal[a]);
    }
    ck_assert(synth_angle_deg(res[1].normal, UP) > 1e-4);
}
END_TEST

START_TEST(test_thesis_baseline_runs)
{
    /* The thesis's option set on the noisy box: a pick on the box, axis
     * within a few degrees of vertical when it lands on the top. */
    scene s;
    scene_init(&s);
    scene_box(&s, 0.0005);
    grasp_params_thesis(&s.p);
    ck_assert_int_eq(scene_run(&s), PNC_OK);
    ck_assert_int_le(s.r.n_tried, 1);
    ck_assert_float_ge(s.r.contact_m[0], 0.94f - 0.002f);
    ck_assert_float_le(s.r.contact_m[0], 1.06f + 0.002f);
    assert_pose_consistent(&s.r);
    scene_free(&s);
}
END_TEST

int main(void)
{
    Suite *su = suite_create("grasp_select");
    TCase *tc = tcase_create("scenes");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_box_top_face_centre);
    tcase_add_test(tc, test_tilted_face_gives_tilt);
    tcase_add_test(tc, test_forbid_takes_next);
    tcase_add_test(tc, test_seal_rejects_groove);
    tcase_add_test(tc, test_angle_limit_takes_flat_face);
    tcase_add_test(tc, test_reach_takes_next);
    tcase_add_test(tc, test_collision_takes_next);
    tcase_add_test(tc, test_table_slab_collision);
    tcase_add_test(tc, test_improper_calibration_refused);
    tcase_add_test(tc, test_bad_input_refused);
    tcase_add_test(tc, test_level_top_on_noisy_box);
    tcase_add_test(tc, test_level_top_not_on_quiet_box);
    tcase_add_test(tc, test_thesis_baseline_runs);
    suite_add_tcase(su, tc);
    SRunner *sr = srunner_create(su);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

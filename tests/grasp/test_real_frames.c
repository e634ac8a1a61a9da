/* test_real_frames.c — the whole path on the real frames of
 * ../shared/data/real (MANIFEST.md's click targets): segmentation and
 * target from the clicked pixel, then the grasp with
 * ignore_reach (the frames come from other set-ups). The grasp point must
 * project inside the object's box and its normal must face the camera, and
 * the final object cloud must be the whole object: the convex hull of its
 * pixels covers at least MIN_COVER of the box and lies at least MIN_INSIDE
 * inside it (the boxes are read off the pictures by eye, hence the
 * margins). */
#include "perception_c/input/frame.h"
#include "perception_c/grasp/grasp.h"
#include "perception_c/pipeline/params.h"
#include "perception_c/pipeline/pipeline.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MIN_COVER  0.40
#define MIN_INSIDE 0.90

static const char *real_root(void)
{
    const char *e = getenv("PNC_REAL_DATA");
    return e && *e ? e : "../shared/data/real";
}

typedef struct {
    char folder[64];
    int u, v, bbox[4];
} click;

static double cross2(const double o[2], const double a[2], const double b[2])
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int cmp_pt(const void *a, const void *b)
{
    const double *p = a, *q = b;
    if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
    return (p[1] > q[1]) - (p[1] < q[1]);
}

/* Andrew's monotone chain: pts (sorted in place) to the hull, counter-
 * clockwise in hull; returns its vertex count. hull holds n + 1. */
static int convex_hull(double (*pts)[2], int n, double (*hull)[2])
{
    qsort(pts, (size_t)n, sizeof pts[0], cmp_pt);
    int k = 0;
    for (int i = 0; i < n; i++) {
        while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) k--;
        memcpy(hull[k++], pts[i], sizeof hull[0]);
    }
    for (int i = n - 2, lo = k + 1; i >= 0; i--) {
        while (k >= lo && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) k--;
        memcpy(hull[k++], pts[i], sizeof hull[0]);
    }
    return k > 1 ? k - 1 : k;
}

static int inside_hull(const double (*hull)[2], int m, double x, double y)
{
    const double q[2] = { x, y };
    for (int i = 0; i < m; i++)
        if (cross2(hull[i], hull[(i + 1) % m], q) < 0) return 0;
    return 1;
}

/* The pixels inside the hull of the final cloud's pixels: the share of the
 * box they cover and the share of them inside the box. */
static void hull_cover(const grasp_result *r, const target_result *t, const int bbox[4],
                       double (*pts)[2], double (*hull)[2], double *cover, double *inside)
{
    for (int i = 0; i < r->n_cloud; i++) {
        const target_point *p = &t->p_extended[r->cloud_src[i]];
        pts[i][0] = p->u;
        pts[i][1] = p->v;
    }
    int m = convex_hull(pts, r->n_cloud, hull);
    double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
    for (int i = 0; i < m; i++)
        for (int a = 0; a < 2; a++) {
            lo[a] = fmin(lo[a], hull[i][a]);
            hi[a] = fmax(hi[a], hull[i][a]);
        }
    long in_hull = 0, in_both = 0;
    for (int y = (int)lo[1]; y <= (int)hi[1]; y++)
        for (int x = (int)lo[0]; x <= (int)hi[0]; x++) {
            if (m < 3 || !inside_hull((const double (*)[2])hull, m, x, y)) continue;
            in_hull++;
            in_both += x >= bbox[0] && x <= bbox[2] && y >= bbox[1] && y <= bbox[3];
        }
    double box = (double)(bbox[2] - bbox[0] + 1) * (bbox[3] - bbox[1] + 1);
    *cover = in_both / box;
    *inside = in_hull ? (double)in_both / (double)in_hull : 0.0;
}

/* The rows of the "Click targets" table: | folder | object | u v | x0 y0 x1 y1 | */
static int read_clicks(click *out, int max)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/MANIFEST.md", real_root());
    FILE *f = fopen(path, "r");
    ck_assert_msg(f != NULL, "cannot read %s", path);
    char line[1024];
    int in_table = 0, n = 0;
    while (fgets(line, sizeof line, f) && n < max) {
        if (strncmp(line, "## Click targets", 16) == 0) { in_table = 1; continue; }
        if (!in_table || line[0] != '|') continue;
        char folder[64], object[256];
        click c;
        if (sscanf(line, "| %63[^ |] | %255[^|]| %d %d | %d %d %d %d |", folder, object, &c.u, &c.v,
                   &c.bbox[0], &c.bbox[1], &c.bbox[2], &c.bbox[3]) == 8) {
            snprintf(c.folder, sizeof c.folder, "%s", folder);
            out[n++] = c;
        }
    }
    fclose(f);
    return n;
}

START_TEST(test_click_targets_grasp_inside_box)
{
    click clicks[32];
    int n = read_clicks(clicks, 32);
    ck_assert_int_ge(n, 8);
    pnc_params params;
    params_default(&params);
    pipeline *pl = pipeline_create(&params);
    frame *f = frame_create();
    grasp_ctx *g = grasp_ctx_create(640 * 480);
    float (*raw)[3] = malloc(640 * 480 * sizeof *raw), (*ext)[3] = malloc(640 * 480 * sizeof *ext);
    double (*pts)[2] = malloc(640 * 480 * sizeof *pts), (*hull)[2] = malloc((640 * 480 + 1) * sizeof *hull);
    ck_assert(pl && f && g && raw && ext && pts && hull);
    char failures[4096] = "";
    for (int k = 0; k < n; k++) {
        const click *c = &clicks[k];
        char dir[4200], err[512];
        snprintf(dir, sizeof dir, "%s/%s", real_root(), c->folder);
        ck_assert_msg(frame_load(f, dir, 0, err, sizeof err) == 0, "%s", err);
        ck_assert_int_le(f->width * f->height, 640 * 480);
        ck_assert_msg(pipeline_segment(pl, f, err, sizeof err) == 0, "%s", err);
        target_result t;
        int px[2] = { c->u, c->v };
        ck_assert_msg(pipeline_target(pl, px, &t, err, sizeof err) == 0, "%s: %s", c->folder, err);
        /* No calibration file: the frame's planes need not be the table
         * (pipeline.c), the grasp's filter fits its own. */
        ck_assert_int_eq(t.has_support, 0);
        for (size_t i = 0; i < t.n_raw; i++)
            memcpy(raw[i], t.p_raw[i].xyz, sizeof raw[i]);
        for (size_t i = 0; i < t.n_extended; i++)
            memcpy(ext[i], t.p_extended[i].xyz, sizeof ext[i]);
        /* The colour as loaded, for the seam test. */
        grasp_image im = { f->rgb, f->width, f->height, f->cam.fx, f->cam.fy, f->cam.cx, f->cam.cy };
        const frame *pf = pipeline_frame(pl);
        rigid3 T;
        memcpy(T.R, pf->T_robot_cam.R, sizeof T.R);
        memcpy(T.t, pf->T_robot_cam.t, sizeof T.t);
        grasp_params gp;
        grasp_params_default(&gp);
        grasp_input in = { .raw = (const float (*)[3])raw, .n_raw = (int)t.n_raw,
                           .ext = (const float (*)[3])ext, .n_ext = (int)t.n_extended,
                           .ext_object = t.object,
                           .ignore_reach = 1, .image = &im };
        grasp_result r;
        int rc = grasp_run(g, &gp, &T, &in, &r);
        ck_assert_msg(rc == PNC_OK, "%s %d,%d: %s", c->folder, c->u, c->v, r.err);
        /* Back to the camera: p_cam = R^T (p - t), n_cam = R^T n. */
        double pc[3], nc[3], d[3];
        for (int a = 0; a < 3; a++)
            d[a] = r.contact_m[a] - T.t[a];
        for (int a = 0; a < 3; a++) {
            pc[a] = T.R[0 * 3 + a] * d[0] + T.R[1 * 3 + a] * d[1] + T.R[2 * 3 + a] * d[2];
            nc[a] = T.R[0 * 3 + a] * r.normal[0] + T.R[1 * 3 + a] * r.normal[1] + T.R[2 * 3 + a] * r.normal[2];
        }
        double uv[2];
        frame_project(pf, pc, uv);
        double cover, inside;
        hull_cover(&r, &t, c->bbox, pts, hull, &cover, &inside);
        printf("real %-12s %3d,%3d: cloud %5d points, hull covers %5.1f %% of the box, %5.1f %% inside it; "
               "grasp at %.0f,%.0f\n", c->folder, c->u, c->v, r.n_cloud, 100.0 * cover, 100.0 * inside,
               uv[0], uv[1]);
        if (cover < MIN_COVER || inside < MIN_INSIDE) {
            size_t l = strlen(failures);
            snprintf(failures + l, sizeof failures - l, " %s %d,%d (%.0f %% / %.0f %%)", c->folder, c->u,
                     c->v, 100.0 * cover, 100.0 * inside);
        }
        ck_assert_msg(uv[0] >= c->bbox[0] && uv[0] <= c->bbox[2] && uv[1] >= c->bbox[1] &&
                      uv[1] <= c->bbox[3],
                      "%s %d,%d: grasp projects to %.1f,%.1f outside %d %d %d %d", c->folder, c->u,
                      c->v, uv[0], uv[1], c->bbox[0], c->bbox[1], c->bbox[2], c->bbox[3]);
        double lp = sqrt(pc[0] * pc[0] + pc[1] * pc[1] + pc[2] * pc[2]);
        double facing = -(nc[0] * pc[0] + nc[1] * pc[1] + nc[2] * pc[2]) / lp;
        ck_assert_msg(facing > 0.0, "%s %d,%d: normal faces away (cos %.3f)", c->folder, c->u, c->v, facing);
        double ql = sqrt(r.quat[0] * r.quat[0] + r.quat[1] * r.quat[1] + r.quat[2] * r.quat[2] +
                         r.quat[3] * r.quat[3]);
        ck_assert_double_eq_tol(ql, 1.0, 1e-6);
        ck_assert(r.quat[0] >= 0.0);
    }
    ck_assert_msg(failures[0] == 0, "object cloud not the whole object (cover %.0f %%, inside %.0f %% needed):%s",
                  100.0 * MIN_COVER, 100.0 * MIN_INSIDE, failures);
    free(raw);
    free(ext);
    free(pts);
    free(hull);
    grasp_ctx_destroy(g);
    frame_destroy(f);
    pipeline_destroy(pl);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("grasp_real_frames");
    TCase *tc = tcase_create("manifest");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_click_targets_grasp_inside_box);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed ? 1 : 0;
}

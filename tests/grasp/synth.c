/* synth.c — synthetic clouds; see synth.h. */
#include "tests/grasp/synth.h"

#include <math.h>
#include <stdlib.h>

void synth_init(synth_cloud *c, int cap)
{
    c->p = malloc((size_t)cap * sizeof *c->p);
    c->n = 0;
    c->cap = cap;
}

void synth_free(synth_cloud *c)
{
    free(c->p);
    c->p = NULL;
    c->n = c->cap = 0;
}

static double uniform01(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return ((*s >> 11) + 0.5) / 9007199254740992.0;
}

double synth_gauss(uint64_t *s)
{
    double u = uniform01(s), v = uniform01(s);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

void synth_rect(synth_cloud *c, const double o[3], const double u[3], const double v[3],
                double step_m, double sigma_m, uint64_t *rng)
{
    double lu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double lv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
    double ln = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int a = 0; a < 3; a++)
        n[a] /= ln;
    int nu = (int)floor(lu / step_m + 1e-9), nv = (int)floor(lv / step_m + 1e-9);
    for (int i = 0; i <= nu; i++)
        for (int j = 0; j <= nv; j++) {
            if (c->n >= c->cap)
                return;
            double su = i * step_m / lu, sv = j * step_m / lv;
            double e = sigma_m > 0.0 ? sigma_m * synth_gauss(rng) : 0.0;
            for (int a = 0; a < 3; a++)
                c->p[c->n][a] = (float)(o[a] + su * u[a] + sv * v[a] + e * n[a]);
            c->n++;
        }
}

void synth_box_visible(synth_cloud *c, const double lo[3], const double hi[3], double step_m,
                       double sigma_m, uint64_t *rng)
{
    double top_o[3] = { lo[0], lo[1], hi[2] };
    double top_u[3] = { hi[0] - lo[0], 0, 0 }, top_v[3] = { 0, hi[1] - lo[1], 0 };
    synth_rect(c, top_o, top_u, top_v, step_m, sigma_m, rng);
    /* -X face, below the top edge (the edge itself belongs to the top). */
    double fr_o[3] = { lo[0], lo[1], lo[2] };
    double fr_u[3] = { 0, hi[1] - lo[1], 0 }, fr_v[3] = { 0, 0, hi[2] - lo[2] - step_m };
    synth_rect(c, fr_o, fr_u, fr_v, step_m, sigma_m, rng);
}

void synth_to_camera(const rigid3 *T, synth_cloud *c, int from)
{
    const double *R = T->R;
    for (int i = from; i < c->n; i++) {
        double d[3] = { c->p[i][0] - T->t[0], c->p[i][1] - T->t[1], c->p[i][2] - T->t[2] };
        for (int a = 0; a < 3; a++)
            c->p[i][a] = (float)(R[0 * 3 + a] * d[0] + R[1 * 3 + a] * d[1] + R[2 * 3 + a] * d[2]);
    }
}

double synth_angle_deg(const float a[3], const double b[3])
{
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    double la = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
    double lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    double c = d / (la * lb);
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    return acos(c) * 180.0 / M_PI;
}

/* Robot point -> pixel of the pinhole camera of T. 0, or -1 behind it. */
static int to_pixel(const rigid3 *T, const synth_camera *cam, const double p[3], double uv[2])
{
    const double *R = T->R;
    double d[3] = { p[0] - T->t[0], p[1] - T->t[1], p[2] - T->t[2] }, c[3];
    for (int a = 0; a < 3; a++)
        c[a] = R[0 * 3 + a] * d[0] + R[1 * 3 + a] * d[1] + R[2 * 3 + a] * d[2];
    if (!(c[2] > 0.0))
        return -1;
    uv[0] = cam->fx * c[0] / c[2] + cam->cx;
    uv[1] = cam->fy * c[1] / c[2] + cam->cy;
    return 0;
}

void synth_image_plane(uint8_t *rgb, const rigid3 *T, const synth_camera *cam, double plane_z,
                       synth_color_fn fn, void *user, double noise_sigma, uint64_t *rng)
{
    const double *R = T->R;
    for (int v = 0; v < cam->height; v++)
        for (int u = 0; u < cam->width; u++) {
            uint8_t *px = rgb + 3 * ((size_t)v * cam->width + u);
            /* The ray in the robot frame: R (x, y, 1). */
            double c[3] = { (u - cam->cx) / cam->fx, (v - cam->cy) / cam->fy, 1.0 }, d[3];
            for (int a = 0; a < 3; a++)
                d[a] = R[a * 3 + 0] * c[0] + R[a * 3 + 1] * c[1] + R[a * 3 + 2] * c[2];
            px[0] = px[1] = px[2] = 0;
            if (!(d[2] < 0.0))
                continue;
            double s = (plane_z - T->t[2]) / d[2];
            double col[3];
            fn(T->t[0] + s * d[0], T->t[1] + s * d[1], user, col);
            for (int k = 0; k < 3; k++) {
                double x = col[k] + (noise_sigma > 0.0 ? noise_sigma * synth_gauss(rng) : 0.0);
                px[k] = (uint8_t)(x < 1.0 ? 1.0 : x > 255.0 ? 255.0 : lround(x));
            }
        }
}

void synth_image_line(uint8_t *rgb, const rigid3 *T, const synth_camera *cam, const double a[3],
                      const double b[3], double factor)
{
    double ua[2], ub[2];
    if (to_pixel(T, cam, a, ua) || to_pixel(T, cam, b, ub))
        return;
    /* One pixel a step along the major image axis: a line one pixel wide. */
    double du = ub[0] - ua[0], dv = ub[1] - ua[1];
    int n = (int)ceil(fmax(fabs(du), fabs(dv)));
    for (int k = 0; k <= n; k++) {
        double t = n > 0 ? (double)k / n : 0.0;
        long u = lround(ua[0] + t * du), v = lround(ua[1] + t * dv);
        if (u < 0 || v < 0 || u >= cam->width || v >= cam->height)
            continue;
        uint8_t *px = rgb + 3 * ((size_t)v * cam->width + (size_t)u);
        for (int c = 0; c < 3; c++)
            px[c] = (uint8_t)lround(px[c] * factor);
    }
}

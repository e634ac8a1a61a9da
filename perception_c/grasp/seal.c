/* seal.c — ring plane residual, sector coverage, lip spread and gap,
 * seams; see seal.h. */
#include "perception_c/grasp/seal.h"

#include "perception_c/shim/eigen_shim.h"

#include <math.h>
#include <string.h>

/* Solves the 6x6 system A x = b in place (Gaussian elimination, partial
 * pivoting); -1 when singular. */
static int solve6(double A[6][6], double b[6], double x[6])
{
    for (int c = 0; c < 6; c++) {
        int piv = c;
        for (int r = c + 1; r < 6; r++)
            if (fabs(A[r][c]) > fabs(A[piv][c]))
                piv = r;
        if (fabs(A[piv][c]) < 1e-12)
            return -1;
        if (piv != c) {
            for (int k = 0; k < 6; k++) {
                double t = A[c][k]; A[c][k] = A[piv][k]; A[piv][k] = t;
            }
            double t = b[c]; b[c] = b[piv]; b[piv] = t;
        }
        for (int r = c + 1; r < 6; r++) {
            double f = A[r][c] / A[c][c];
            for (int k = c; k < 6; k++)
                A[r][k] -= f * A[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = 5; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < 6; k++)
            s -= A[r][k] * x[k];
        x[r] = s / A[r][r];
    }
    return 0;
}

/* An orthonormal frame (e1, e2) of the plane normal to unit v. */
static void plane_frame(const double v[3], double e1[3], double e2[3])
{
    double hx[3] = { fabs(v[0]) < 0.9 ? 1.0 : 0.0, fabs(v[0]) < 0.9 ? 0.0 : 1.0, 0.0 };
    e1[0] = v[1] * hx[2] - v[2] * hx[1];
    e1[1] = v[2] * hx[0] - v[0] * hx[2];
    e1[2] = v[0] * hx[1] - v[1] * hx[0];
    double l = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (int a = 0; a < 3; a++)
        e1[a] /= l;
    e2[0] = v[1] * e1[2] - v[2] * e1[1];
    e2[1] = v[2] * e1[0] - v[0] * e1[2];
    e2[2] = v[0] * e1[1] - v[1] * e1[0];
}

/* Least squares h = a u^2 + b uw + c w^2 + d u + e w + f of the points
 * idx[0..n) in the frame (e1, e2, v) at p, u and w scaled by 1/R for
 * conditioning. -1 when singular. */
static int fit_quadric(const float (*pts)[3], const int *idx, int n, const float p[3], const double e1[3],
                       const double e2[3], const double v[3], double R, double x[6])
{
    double A[6][6] = { { 0 } }, b[6] = { 0 };
    for (int t = 0; t < n; t++) {
        const float *q = pts[idx[t]];
        double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
        double u = (d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2]) / R;
        double w = (d[0] * e2[0] + d[1] * e2[1] + d[2] * e2[2]) / R;
        double h = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
        double f[6] = { u * u, u * w, w * w, u, w, 1.0 };
        for (int i = 0; i < 6; i++) {
            for (int k = 0; k < 6; k++)
                A[i][k] += f[i] * f[k];
            b[i] += f[i] * h;
        }
    }
    return solve6(A, b, x);
}

/* The lip's height spread at radius R round p: a quadric h(x, y) fitted to
 * the points idx[0..n) in the frame (e1, e2, v), evaluated on the circle of
 * radius R with the cup's axis along the quadric's normal at p (axis_out:
 * the tilt that takes out the quadric's linear terms, at most
 * SEAL_AXIS_MAX_TILT from v; the quadratic terms then give the spread).
 * With iters > 0 the quadric is fitted again in the frame of the axis the
 * last fit gave: in a tilted frame a curved surface's odd terms leak into
 * the linear ones that are the tilt, and the quadratic ones are measured
 * across a slanted disc. *gap_out: the highest point of the cup's face
 * (centre, half radius, lip: the world's contact pattern) above the lowest
 * point of the lip circle, the largest gap once the face touches. frame_out
 * (e1, e2, v of the last fit, 9 doubles) and coef_out are what the sector
 * test measures heights with. NAN (axis_out = v) when a fit is singular. */
#define SEAL_AXIS_MAX_TILT 0.18   /* rad, ~10 deg: beyond, the fit is noise */
#define LIP_SAMPLES 32       /* round the lip circle */
#define FACE_SAMPLES 8       /* round the half-radius circle of the face */
/* A tube in the wide disc's quadric xw (frame w1, w2; u, w scaled by
 * 1/R): its Hessian curves convexly (h falls, h being outward) across
 * with a radius R^2 / (2 |lambda|) up to rmax_m and along by at most
 * ratio of that (a mouse's top, (b/a)^2 >= 0.17 by eval_gen.c's ranges,
 * is no tube at 0.12). Then 1 and, in flat_out, the unit direction along
 * the tube. */
static int tube_along(const double xw[6], const double w1[3], const double w2[3], double R, double rmax_m,
                      double ratio, double flat_out[3])
{
    double a = xw[0], b = 0.5 * xw[1], c = xw[2];
    double m = 0.5 * (a + c), dd = sqrt(0.25 * (a - c) * (a - c) + b * b);
    double l_curved = m - dd, l_flat = m + dd;
    if (!(l_curved < 0.0) || fabs(l_flat) > ratio * fabs(l_curved) || R * R / (2.0 * fabs(l_curved)) > rmax_m)
        return 0;
    /* The eigenvector of l_flat: (b, l_flat - a) or (l_flat - c, b). */
    double f1 = b, f2 = l_flat - a;
    if (f1 * f1 + f2 * f2 < 1e-24) {
        f1 = l_flat - c;
        f2 = b;
    }
    double fl = sqrt(f1 * f1 + f2 * f2);
    if (fl < 1e-12) {
        f1 = 1.0;
        f2 = 0.0;
        fl = 1.0;
    }
    for (int k = 0; k < 3; k++)
        flat_out[k] = (f1 * w1[k] + f2 * w2[k]) / fl;
    return 1;
}

/* The tilt along a tube (unit flat, in the plane normal to v) from the
 * points of the strip |along| <= half_len, |across| <= half_width round p
 * (the voxel index's, into idx[0..cap)), kept within outlier_m of the
 * wide quadric xw (frame e1, e2, v, scaled by 1/R) extended: a quadric
 * fitted in the strip's frame. Returns the slope dh/d(along) at p, or
 * NAN when the strip holds too few points or the fit is singular. Along
 * a tube the surface is smooth over many centimetres, so the strip sees
 * 3-4 times the length of the wide disc; across it stays on the cup's
 * width, where the silhouettes' biased depth does not reach. */
static double tube_slope_along(const voxel_index *vi, const float (*pts)[3], int *idx, int cap, const float p[3],
                               const double e1[3], const double e2[3], const double v[3], const double xw[6],
                               double R, const double flat[3], double half_len, double half_width,
                               double outlier_m, double *rise_out)
{
    double across[3] = { v[1] * flat[2] - v[2] * flat[1], v[2] * flat[0] - v[0] * flat[2],
                         v[0] * flat[1] - v[1] * flat[0] };
    float rq = (float)(sqrt(half_len * half_len + half_width * half_width) + half_width);
    int cnt = voxel_index_radius(vi, p, rq, idx, cap);
    if (cnt > cap)
        cnt = cap;
    int m = 0;
    for (int t = 0; t < cnt; t++) {
        const float *q = pts[idx[t]];
        double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
        double a = d[0] * flat[0] + d[1] * flat[1] + d[2] * flat[2];
        double c = d[0] * across[0] + d[1] * across[1] + d[2] * across[2];
        if (fabs(a) > half_len || fabs(c) > half_width)
            continue;
        double u = (d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2]) / R;
        double w = (d[0] * e2[0] + d[1] * e2[1] + d[2] * e2[2]) / R;
        double h = d[0] * v[0] + d[1] * v[1] + d[2] * v[2] -
                   (xw[0] * u * u + xw[1] * u * w + xw[2] * w * w + xw[3] * u + xw[4] * w + xw[5]);
        if (outlier_m > 0.0 && fabs(h) > outlier_m)
            continue;
        idx[m++] = idx[t];
    }
    double x[6];
    if (m < 24 || fit_quadric(pts, idx, m, p, flat, across, v, R, x) != 0)
        return NAN;
    *rise_out = x[0];
    return x[3] / R;
}

static float lip_spread(const voxel_index *vi, const float (*pts)[3], int *idx, int n, int cap, const float p[3],
                        const double e1_in[3], const double e2_in[3], const double v_in[3], double R, int iters,
                        double r_small, double outlier_m, double cos_refine, double tube_rmax_m,
                        double tube_ratio, double tube_half_len_m, double axis_out[3], float *gap_out,
                        double coef_out[6], double frame_out[9], int *tube_out, float *rise_out,
                        float dir_out[3])
{
    *tube_out = 0;
    *rise_out = NAN;
    memcpy(axis_out, v_in, 3 * sizeof *axis_out);
    *gap_out = NAN;
    double e1[3], e2[3], v[3], x[6];
    memcpy(e1, e1_in, sizeof e1);
    memcpy(e2, e2_in, sizeof e2);
    memcpy(v, v_in, sizeof v);
    double gx = 0.0, gy = 0.0;
    /* The first fit on the cup's own disc (r_small; all points without a
     * wider disc): its surface, extended, decides which of the wider
     * disc's points the later fits keep. */
    int n_fit = n;
    if (r_small > 0.0) {
        int m = 0;
        for (int t = 0; t < n; t++) {
            const float *q = pts[idx[t]];
            double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
            double h = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - h * h <= r_small * r_small && fabs(h) <= r_small) {
                int k = idx[m]; idx[m] = idx[t]; idx[t] = k;
                m++;
            }
        }
        n_fit = m;
    }
    double axis_small[3] = { v[0], v[1], v[2] };
    for (int it = 0;; it++) {
        if (fit_quadric(pts, idx, n_fit, p, e1, e2, v, R, x) != 0)
            return NAN;
        /* The gradient at p (h per metre), and the normal it gives. */
        gx = x[3] / R;
        gy = x[4] / R;
        double nl = sqrt(1.0 + gx * gx + gy * gy);
        double ax[3];
        for (int a = 0; a < 3; a++)
            ax[a] = (-gx * e1[a] - gy * e2[a] + v[a]) / nl;
        /* At most SEAL_AXIS_MAX_TILT from the ring plane's normal in all. */
        double c0 = ax[0] * v_in[0] + ax[1] * v_in[1] + ax[2] * v_in[2];
        if (c0 < cos(SEAL_AXIS_MAX_TILT)) {
            double t[3], tl = 0.0;
            for (int a = 0; a < 3; a++) {
                t[a] = ax[a] - c0 * v_in[a];
                tl += t[a] * t[a];
            }
            tl = sqrt(tl);
            for (int a = 0; a < 3; a++)
                ax[a] = tl > 0.0 ? cos(SEAL_AXIS_MAX_TILT) * v_in[a] + sin(SEAL_AXIS_MAX_TILT) * t[a] / tl : v_in[a];
        }
        memcpy(axis_out, ax, sizeof ax);
        if (it == 0)
            memcpy(axis_small, ax, sizeof ax);
        if (it >= iters)
            break;
        /* The next fit keeps the points near this one's surface: a wide
         * disc near a rim reaches the wall below it, which would tilt the
         * axis away from the face the cup seats on. */
        if (outlier_m > 0.0) {
            int m = 0;
            for (int t = 0; t < n; t++) {
                const float *q = pts[idx[t]];
                double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
                double u = (d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2]) / R;
                double w = (d[0] * e2[0] + d[1] * e2[1] + d[2] * e2[2]) / R;
                double h = d[0] * v[0] + d[1] * v[1] + d[2] * v[2] -
                           (x[0] * u * u + x[1] * u * w + x[2] * w * w + x[3] * u + x[4] * w + x[5]);
                if (fabs(h) <= outlier_m) {
                    int k = idx[m]; idx[m] = idx[t]; idx[t] = k;
                    m++;
                }
            }
            if (m >= 12)
                n_fit = m;
        } else {
            n_fit = n;
        }
        memcpy(v, ax, sizeof v);
        plane_frame(v, e1, e2);
    }
    /* The axis from the wide disc; the spread and gap from the cup's own
     * disc (radius r_small) in that axis's frame: a quadric fitted wider
     * than the lip bends to the steep sides of a tube and mispredicts
     * the sag under the lip. */
    /* The wide disc's last quadric and frame: is it a tube, and which way
     * does it run. */
    double xw[6], w1[3], w2[3];
    memcpy(xw, x, sizeof xw);
    memcpy(w1, e1, sizeof w1);
    memcpy(w2, e2, sizeof w2);
    double flat[3];
    int tube = r_small > 0.0 && tube_rmax_m > 0.0 && tube_along(xw, w1, w2, R, tube_rmax_m, tube_ratio, flat);
    /* On a tube, the tilt along it from the long strip: the axis keeps
     * the wide disc's tilt across and takes the strip's along (the
     * gradient (gx, gy) of the last fit, in its frame, corrected along
     * flat). idx[n..cap) is free for the strip's points. */
    if (tube && tube_half_len_m > r_small && cap - n >= 64) {
        double rise = NAN;
        double sl = tube_slope_along(vi, pts, idx + n, cap - n, p, e1, e2, v, xw, R, flat, tube_half_len_m,
                                     r_small, outlier_m, &rise);
        if (isfinite(sl)) {
            double f1 = flat[0] * e1[0] + flat[1] * e1[1] + flat[2] * e1[2];
            double f2 = flat[0] * e2[0] + flat[1] * e2[1] + flat[2] * e2[2];
            double old_sl = gx * f1 + gy * f2;
            double ngx = gx + (sl - old_sl) * f1, ngy = gy + (sl - old_sl) * f2;
            double nl = sqrt(1.0 + ngx * ngx + ngy * ngy), ax[3];
            for (int a = 0; a < 3; a++)
                ax[a] = (-ngx * e1[a] - ngy * e2[a] + v[a]) / nl;
            /* Within the same cap of the ring plane's normal as the fits. */
            if (ax[0] * v_in[0] + ax[1] * v_in[1] + ax[2] * v_in[2] >= cos(SEAL_AXIS_MAX_TILT)) {
                memcpy(axis_out, ax, sizeof ax);
                *tube_out = 1;
                *rise_out = (float)rise;
                for (int a = 0; a < 3; a++)
                    dir_out[a] = (float)flat[a];
            }
        }
    }
    if (r_small > 0.0) {
        /* The wide disc refines the small one's axis; it may not overrule
         * it (a wall or a neighbour's surface it reached). */
        double ca = axis_small[0] * axis_out[0] + axis_small[1] * axis_out[1] + axis_small[2] * axis_out[2];
        if (ca < cos_refine)
            memcpy(axis_out, axis_small, sizeof axis_small);
        int m = 0;
        for (int t = 0; t < n; t++) {
            const float *q = pts[idx[t]];
            double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
            double h = d[0] * axis_out[0] + d[1] * axis_out[1] + d[2] * axis_out[2];
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - h * h <= r_small * r_small && fabs(h) <= r_small) {
                int k = idx[m]; idx[m] = idx[t]; idx[t] = k;
                m++;
            }
        }
        memcpy(v, axis_out, sizeof v);
        plane_frame(v, e1, e2);
        if (m < 12 || fit_quadric(pts, idx, m, p, e1, e2, v, R, x) != 0)
            return NAN;
    }
    /* The tilt the axis takes out of this fit's frame (the clamp may have
     * left some of the linear terms in, which then stay in the spread). */
    {
        double c = axis_out[0] * v[0] + axis_out[1] * v[1] + axis_out[2] * v[2];
        double t1 = axis_out[0] * e1[0] + axis_out[1] * e1[1] + axis_out[2] * e1[2];
        double t2 = axis_out[0] * e2[0] + axis_out[1] * e2[1] + axis_out[2] * e2[2];
        gx = c > 0.0 ? -t1 / c : 0.0;
        gy = c > 0.0 ? -t2 / c : 0.0;
    }
    memcpy(coef_out, x, sizeof x);
    memcpy(frame_out, e1, sizeof e1);
    memcpy(frame_out + 3, e2, sizeof e2);
    memcpy(frame_out + 6, v, sizeof v);
    /* Linear terms beyond what the tilt took out stay in the spread. */
    double rx = x[3] - gx * R, ry = x[4] - gy * R;
    /* With the cup disc refitted in the wide disc's axis frame, its own
     * linear terms are noise about that axis (measured: taking them as
     * tilt the cup will have mispredicts more seals than it catches);
     * the spread is the quadratic terms'. */
    if (r_small > 0.0)
        rx = ry = 0.0;
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < LIP_SAMPLES; k++) {
        double th = 2.0 * M_PI * k / LIP_SAMPLES, c = cos(th), s = sin(th);
        double h = x[0] * c * c + x[1] * c * s + x[2] * s * s + rx * c + ry * s;
        if (h < lo) lo = h;
        if (h > hi) hi = h;
    }
    /* The face's highest point: the lip, its centre (h = 0 there, the
     * constant term being common to all) or the half-radius circle. */
    double top = hi > 0.0 ? hi : 0.0;
    for (int k = 0; k < FACE_SAMPLES; k++) {
        double th = 2.0 * M_PI * k / FACE_SAMPLES, c = 0.5 * cos(th), s = 0.5 * sin(th);
        double h = x[0] * c * c + x[1] * c * s + x[2] * s * s + rx * c + ry * s;
        if (h > top) top = h;
    }
    *gap_out = (float)(top - lo);
    return (float)(hi - lo);
}

/* Is q on the ring [rin, rout] round the line through p along n? */
static int in_ring(const float q[3], const float p[3], const float n[3], double rin, double rout)
{
    double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
    double h = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    double rho2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - h * h;
    return rho2 >= rin * rin && rho2 <= rout * rout && fabs(h) <= rout;
}

/* The median of a[0..n) (n >= 1) by selection; reorders a. */
static double seal_median(float *a, int n)
{
    int lo = 0, hi = n - 1, k = n / 2;
    while (lo < hi) {
        float piv = a[(lo + hi) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (a[i] < piv) i++;
            while (a[j] > piv) j--;
            if (i <= j) {
                float t = a[i]; a[i] = a[j]; a[j] = t;
                i++;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    return a[k];
}

const char *seal_why_name(int why)
{
    static const char *names[SEAL_WHY_COUNT] = { "ok", "sparse", "edge", "rough", "curved", "gap", "seam" };
    return why >= 0 && why < SEAL_WHY_COUNT ? names[why] : "?";
}

seal_verdict seal_check(const seal_params *sp, const voxel_index *vi, const float (*pts)[3],
                        const seam_view *seam, const float p[3], const float n[3],
                        float density_per_m2, int *scratch, seal_report *rep)
{
    seal_report r;
    memset(&r, 0, sizeof r);
    memcpy(r.plane_normal, n, sizeof r.plane_normal);
    r.rms_m = NAN;
    r.spread_m = NAN;
    r.gap_m = NAN;
    r.tube_rise_m = NAN;
    double rin = sp->ring_inner * sp->radius_m, rout = sp->ring_outer * sp->radius_m;
    int sectors = sp->sectors < 1 ? 1 : (sp->sectors > SEAL_SECTORS_MAX ? SEAL_SECTORS_MAX : sp->sectors);
    double expected = density_per_m2 * M_PI * (rout * rout - rin * rin) / sectors;

    double rfit = sp->fit_disc && sp->fit_outer > sp->ring_outer ? sp->fit_outer * sp->radius_m : rout;
    int cnt = voxel_index_radius(vi, p, (float)(rfit * 1.5), scratch, SEAL_POINTS_MAX);
    if (cnt > SEAL_POINTS_MAX)
        cnt = SEAL_POINTS_MAX;
    /* The ring's points, radial distance from the axis in [rin, rout],
     * and with fit_disc the disc's inside too (for the quadric only):
     * scratch[0..nd) keeps them, in_ring() tells the ring's apart. */
    double c[3] = { 0, 0, 0 };
    int nr = 0, nd = 0;
    for (int t = 0; t < cnt; t++) {
        const float *q = pts[scratch[t]];
        double d[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
        double h = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        double rho2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - h * h;
        if (rho2 > rfit * rfit || fabs(h) > rfit)
            continue;
        if (rho2 >= rin * rin && rho2 <= rout * rout && fabs(h) <= rout) {
            for (int a = 0; a < 3; a++)
                c[a] += q[a];
            nr++;
        } else if (!sp->fit_disc) {
            continue;
        }
        scratch[nd++] = scratch[t];
    }
    r.n_ring = nr;
    if (nr < 6) {
        seal_verdict v = expected * sectors >= 6.0 * sp->min_expected ? SEAL_BAD : SEAL_UNKNOWN;
        r.why = v == SEAL_BAD ? SEAL_WHY_EDGE : SEAL_WHY_SPARSE;
        if (rep) *rep = r;
        return v;
    }
    for (int a = 0; a < 3; a++)
        c[a] /= nr;
    double cov[6] = { 0 };
    for (int t = 0; t < nd; t++) {
        const float *q = pts[scratch[t]];
        if (nd > nr && !in_ring(q, p, n, rin, rout))
            continue;
        double x = q[0] - c[0], y = q[1] - c[1], z = q[2] - c[2];
        cov[0] += x * x; cov[1] += x * y; cov[2] += x * z;
        cov[3] += y * y; cov[4] += y * z; cov[5] += z * z;
    }
    for (int k = 0; k < 6; k++)
        cov[k] /= nr;
    double v[3], lam[3];
    if (eig_sym3_smallest(cov, v, lam) != 0) {
        r.why = SEAL_WHY_EDGE;
        if (rep) *rep = r;
        return SEAL_BAD;
    }
    if (v[0] * n[0] + v[1] * n[1] + v[2] * n[2] < 0.0)
        for (int a = 0; a < 3; a++)
            v[a] = -v[a];
    for (int a = 0; a < 3; a++)
        r.plane_normal[a] = (float)v[a];
    r.rms_m = (float)sqrt(lam[0] > 0.0 ? lam[0] : 0.0);

    /* Sectors, in the ring's plane. */
    int all[SEAL_SECTORS_MAX] = { 0 }, on[SEAL_SECTORS_MAX] = { 0 };
    double e1[3], e2[3];
    plane_frame(v, e1, e2);
    /* With the quadric, a sector's points lie on the seated surface when
     * they are near it, not near the plane: a tube's ring sags below the
     * plane by more than the height tolerance (6.7 mm at 1.3 R_g on a
     * 15 mm tube), which the spread test judges instead. */
    double quad[6] = { 0 }, qf[9];
    int have_quad = 0, quad_failed = 0;
    if (sp->spread_max_m > 0.0f && nr >= 12) {
        double ax[3];
        float gap;
        r.spread_m = lip_spread(vi, pts, scratch, nd, SEAL_POINTS_MAX, p, e1, e2, v, sp->radius_m, sp->fit_iters,
                                rfit > rout ? rout : 0.0, sp->fit_outlier_k * sp->height_tol_m,
                                cos(sp->refine_max_deg * M_PI / 180.0), sp->tube_radius_max_m,
                                sp->tube_ratio_max, sp->tube_half_len_m, ax, &gap, quad, qf, &r.tube,
                                &r.tube_rise_m, r.tube_dir);
        have_quad = isfinite(r.spread_m);
        quad_failed = !have_quad;
        r.gap_m = isfinite(gap) ? gap - sp->press_m : NAN;
        for (int a = 0; a < 3; a++)
            r.plane_normal[a] = (float)ax[a];
    }
    double qss = 0.0;
    int qn = 0, nh = 0;
    /* Each ring point's |height| off the seated surface and its sector:
     * the sector test runs after the ring's own noise is known. On the
     * stack, not allocated: SEAL_POINTS_MAX bounds nd. */
    float hs[SEAL_POINTS_MAX], dev[SEAL_POINTS_MAX];
    unsigned char sec[SEAL_POINTS_MAX];
    for (int t = 0; t < nd; t++) {
        const float *q = pts[scratch[t]];
        if (nd > nr && !in_ring(q, p, n, rin, rout))
            continue;
        double d[3] = { q[0] - c[0], q[1] - c[1], q[2] - c[2] };
        double h = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
        double dp[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
        double x = dp[0] * e1[0] + dp[1] * e1[1] + dp[2] * e1[2];
        double y = dp[0] * e2[0] + dp[1] * e2[1] + dp[2] * e2[2];
        if (have_quad) {
            /* Heights off the quadric, in the frame it was fitted in. */
            const double *f1 = qf, *f2 = qf + 3, *fv = qf + 6;
            double u = (dp[0] * f1[0] + dp[1] * f1[1] + dp[2] * f1[2]) / sp->radius_m;
            double w = (dp[0] * f2[0] + dp[1] * f2[1] + dp[2] * f2[2]) / sp->radius_m;
            h = dp[0] * fv[0] + dp[1] * fv[1] + dp[2] * fv[2] -
                (quad[0] * u * u + quad[1] * u * w + quad[2] * w * w + quad[3] * u + quad[4] * w + quad[5]);
        }
        if (have_quad) {
            qss += h * h;
            qn++;
        }
        int s = (int)((atan2(y, x) + M_PI) / (2.0 * M_PI) * sectors);
        if (s >= sectors) s = sectors - 1;
        if (s < 0) s = 0;
        hs[nh] = (float)h;
        sec[nh++] = (unsigned char)s;
    }
    /* The height tolerance follows the ring's measured noise: on a dark
     * or shiny top the sensor's depth noise is up to 6 x the range model's
     * (sensor.c's material gain), and with 2-5 points a sector, 2 noisy
     * ones made a flat face an "edge". The noise is measured within the
     * sectors (each point about its sector's mean, 1.4826 x the median
     * |deviation|, the mean's share of a sector of m points taken out by
     * sqrt(m / (m - 1))): a step or an edge moves whole sectors off the
     * plane, not the scatter inside them, so it does not widen the
     * tolerance it is judged by; noise_tol_max_m caps it. */
    double tol = sp->height_tol_m, sigma_ring = 0.0;
    if (sp->noise_k > 0.0f && nh >= 12) {
        double sum[SEAL_SECTORS_MAX] = { 0 };
        int cnt_s[SEAL_SECTORS_MAX] = { 0 }, nv = 0;
        for (int t = 0; t < nh; t++) {
            sum[sec[t]] += hs[t];
            cnt_s[sec[t]]++;
        }
        for (int t = 0; t < nh; t++) {
            int m = cnt_s[sec[t]];
            if (m >= 2)
                dev[nv++] = (float)(fabs(hs[t] - sum[sec[t]] / m) * sqrt((double)m / (m - 1)));
        }
        if (nv >= 12) {
            sigma_ring = 1.4826 * seal_median(dev, nv);
            double t_noise = sp->noise_k * sigma_ring;
            if (t_noise > sp->noise_tol_max_m)
                t_noise = sp->noise_tol_max_m;
            if (t_noise > tol)
                tol = t_noise;
        }
    }
    r.height_tol_m = (float)tol;
    for (int t = 0; t < nh; t++) {
        all[sec[t]]++;
        if (fabs(hs[t]) <= tol)
            on[sec[t]]++;
    }
    int good = 0, bad = 0;
    for (int s = 0; s < sectors; s++) {
        if (all[s] == 0) {
            if (expected >= sp->min_expected)
                bad++;   /* an edge or a hole where points should be */
        } else if ((float)on[s] >= sp->sector_on_frac * (float)all[s]) {
            good++;
        } else {
            bad++;       /* a groove or a step under the lip */
        }
    }
    /* The ring's roughness about the surface the lip seats on: with the
     * quadric, its residual (noise, bumps), not the plane's, which on a
     * tube is the sag the spread test judges (1.5-2 mm rms on a 16 mm
     * tube: every ridge spot of a banana used to fail as "rough"). */
    if (sp->rms_of_quadric && have_quad && qn > 0)
        r.rms_m = (float)sqrt(qss / qn);
    r.coverage = (float)good / (float)sectors;
    r.bad_sectors = bad;
    seal_verdict verdict = r.coverage >= sp->min_coverage ? SEAL_OK : SEAL_UNKNOWN;
    /* A ring whose curvature could not be measured cannot be called
     * sealed: too few points under the lip once the axis moved, or too
     * few on the ring (under 12) to fit the quadric at all, when the plane
     * of those few gives the axis (on the evaluation's box and can tops
     * such spots were verified with the axis 10-28 deg off). */
    if (quad_failed || (sp->spread_max_m > 0.0f && !have_quad))
        verdict = SEAL_UNKNOWN;
    if (sp->agree_max_deg > 0.0f && have_quad &&
        r.plane_normal[0] * n[0] + r.plane_normal[1] * n[1] + r.plane_normal[2] * n[2] < cosf(sp->agree_max_deg * (float)M_PI / 180.0f))
        verdict = SEAL_UNKNOWN;
    /* The roughness allowed takes the measured noise in as the range
     * model's does (grasp.c): rms over the ring about the surface is
     * noise and unevenness together, and only what the within-sector
     * noise does not explain is unevenness. */
    double rms_max = sqrt((double)sp->rms_max_m * sp->rms_max_m + sigma_ring * sigma_ring);
    r.why = verdict == SEAL_OK ? SEAL_WHY_NONE : SEAL_WHY_SPARSE;
    if (bad > 0)
        r.why = SEAL_WHY_EDGE;
    else if (r.rms_m > rms_max)
        r.why = SEAL_WHY_ROUGH;
    else if (seam && seam_ring_crosses(seam, p, r.plane_normal, sp->radius_m))
        r.why = SEAL_WHY_SEAM;     /* air leaks along the line */
    else if (sp->spread_max_m > 0.0f && r.spread_m > sp->spread_max_m)
        r.why = SEAL_WHY_CURVED;   /* the lip cannot follow this curvature */
    else if (sp->spread_max_m > 0.0f && r.gap_m > sp->spread_max_m)
        r.why = SEAL_WHY_GAP;      /* the lip stays off the surface somewhere */
    if (r.why > SEAL_WHY_SPARSE)
        verdict = SEAL_BAD;
    if (rep)
        *rep = r;
    return verdict;
}

/* cloud_filter.c — the cloud filters; see cloud_filter.h. */
#include "perception_c/grasp/cloud_filter.h"

#include "perception_c/shim/eigen_shim.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define NBR_MAX 4096
#define SOR_K_MAX 64

struct cloud_filter {
    int          cap;
    voxel_index *vi;
    uint8_t     *flag;
    int         *queue;
    float       *val;
    int          nbr[NBR_MAX];
    float        sample[2048][3];
};

cloud_filter *cloud_filter_create(int cap)
{
    cloud_filter *cf = calloc(1, sizeof *cf);
    if (!cf)
        return NULL;
    cf->cap = cap;
    cf->vi = voxel_index_create(cap);
    cf->flag = malloc((size_t)cap);
    cf->queue = malloc((size_t)cap * sizeof *cf->queue);
    cf->val = malloc((size_t)cap * sizeof *cf->val);
    if (!cf->vi || !cf->flag || !cf->queue || !cf->val) {
        cloud_filter_destroy(cf);
        return NULL;
    }
    return cf;
}

void cloud_filter_destroy(cloud_filter *cf)
{
    if (!cf)
        return;
    voxel_index_destroy(cf->vi);
    free(cf->flag);
    free(cf->queue);
    free(cf->val);
    free(cf);
}

static void centroid(const float (*p)[3], int n, double c[3])
{
    c[0] = c[1] = c[2] = 0.0;
    for (int i = 0; i < n; i++)
        for (int a = 0; a < 3; a++)
            c[a] += p[i][a];
    for (int a = 0; a < 3; a++)
        c[a] /= (n > 0 ? n : 1);
}

static double dist_to(const float p[3], const double c[3])
{
    double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Mean and standard deviation of the distances of p to c. */
static void dist_stats(const float (*p)[3], int n, const double c[3], double *mu, double *sd)
{
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < n; i++) {
        double d = dist_to(p[i], c);
        s += d;
        s2 += d * d;
    }
    *mu = n > 0 ? s / n : 0.0;
    double var = n > 0 ? s2 / n - *mu * *mu : 0.0;
    *sd = var > 0.0 ? sqrt(var) : 0.0;
}

int cloud_two_cloud_thesis(const float (*raw)[3], int n_raw, const float (*ext)[3], int n_ext,
                           float sigma_k, int *keep)
{
    if (n_raw <= 0 || n_ext <= 0)
        return 0;
    double c[3], mu, sd;
    centroid(raw, n_raw, c);
    dist_stats(raw, n_raw, c, &mu, &sd);
    double alpha = mu - sigma_k * sd;
    int m = 0;
    for (int i = 0; i < n_ext; i++)
        if (dist_to(ext[i], c) <= alpha)
            keep[m++] = i;
    return m;
}

void cloud_gather(const float (*in)[3], const int *keep, int n_keep, float (*out)[3])
{
    for (int i = 0; i < n_keep; i++)
        memcpy(out[i], in[keep[i]], sizeof out[i]);
}

int cloud_fit_plane(const float (*pts)[3], int n, float plane[4], float *rms)
{
    if (n < 3)
        return -1;
    double c[3];
    centroid(pts, n, c);
    double cov[6] = { 0 };
    for (int i = 0; i < n; i++) {
        double x = pts[i][0] - c[0], y = pts[i][1] - c[1], z = pts[i][2] - c[2];
        cov[0] += x * x; cov[1] += x * y; cov[2] += x * z;
        cov[3] += y * y; cov[4] += y * z; cov[5] += z * z;
    }
    for (int k = 0; k < 6; k++)
        cov[k] /= n;
    double v[3], lam[3];
    if (eig_sym3_smallest(cov, v, lam) != 0)
        return -1;
    plane[0] = (float)v[0];
    plane[1] = (float)v[1];
    plane[2] = (float)v[2];
    plane[3] = (float)-(v[0] * c[0] + v[1] * c[1] + v[2] * c[2]);
    if (rms)
        *rms = (float)sqrt(lam[0] > 0.0 ? lam[0] : 0.0);
    return 0;
}

static inline float plane_dist(const float pl[4], const float p[3])
{
    return pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] + pl[3];
}

/* A small deterministic generator: the same frame gives the same plane. */
static inline uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* RANSAC over the points with flag == 0; cf->sample holds a subsample used
 * to score hypotheses. Without up: the plane with the most inliers. With
 * up: among the near-horizontal hypotheses holding at least min_frac of
 * the sample and lying under c_raw, the lowest. Returns the inlier share
 * of the chosen plane (0: none). */
static float ransac_plane(cloud_filter *cf, const float (*ext)[3], int n_ext,
                          const cloud_connected_params *p, const double c_raw[3], float best[4])
{
    int n_cand = 0;
    for (int i = 0; i < n_ext; i++)
        if (!cf->flag[i])
            n_cand++;
    if (n_cand < 3)
        return 0.0f;
    int cap = (int)(sizeof cf->sample / sizeof cf->sample[0]);
    int stride = n_cand / cap + 1, m = 0, seen = 0;
    for (int i = 0; i < n_ext && m < cap; i++)
        if (!cf->flag[i] && seen++ % stride == 0)
            memcpy(cf->sample[m++], ext[i], sizeof cf->sample[0]);
    if (m < 3)
        return 0.0f;
    float ul = sqrtf(p->up[0] * p->up[0] + p->up[1] * p->up[1] + p->up[2] * p->up[2]);
    int use_up = ul > 0.5f;
    float up[3] = { 0, 0, 0 };
    if (use_up)
        for (int a = 0; a < 3; a++) up[a] = p->up[a] / ul;
    float cos_up = cosf(p->up_max_deg * (float)M_PI / 180.0f);
    int min_in = (int)ceilf(p->plane_min_frac * (float)m);
    if (min_in < 3) min_in = 3;
    float craw[3] = { (float)c_raw[0], (float)c_raw[1], (float)c_raw[2] };
    uint32_t seed = 12345u;
    int best_in = 0;
    float best_h = INFINITY;
    for (int it = 0; it < p->plane_iters; it++) {
        const float *a = cf->sample[lcg(&seed) % (uint32_t)m];
        const float *b = cf->sample[lcg(&seed) % (uint32_t)m];
        const float *c = cf->sample[lcg(&seed) % (uint32_t)m];
        float u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
        float v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
        float nrm[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0] };
        float len = sqrtf(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (!(len > 1e-9f))
            continue;
        float pl[4] = { nrm[0] / len, nrm[1] / len, nrm[2] / len, 0.0f };
        float h = 0.0f;
        if (use_up) {
            float cu = pl[0] * up[0] + pl[1] * up[1] + pl[2] * up[2];
            if (cu < 0.0f) { pl[0] = -pl[0]; pl[1] = -pl[1]; pl[2] = -pl[2]; cu = -cu; }
            if (cu < cos_up)
                continue;
        }
        pl[3] = -(pl[0] * a[0] + pl[1] * a[1] + pl[2] * a[2]);
        if (use_up) {
            /* Its height where the vertical through raw's centroid meets
             * it, relative to that centroid: the support lies under it. */
            float cu = pl[0] * up[0] + pl[1] * up[1] + pl[2] * up[2];
            h = -(plane_dist(pl, craw)) / cu;
            if (h > -0.5f * p->plane_dist_m)
                continue;
        }
        int in = 0;
        for (int i = 0; i < m; i++)
            if (fabsf(plane_dist(pl, cf->sample[i])) <= p->plane_dist_m)
                in++;
        int better = use_up ? (in >= min_in && (h < best_h - p->plane_dist_m ||
                                                (fabsf(h - best_h) <= p->plane_dist_m && in > best_in)))
                            : in > best_in;
        if (better) {
            best_in = in;
            best_h = h;
            memcpy(best, pl, sizeof pl);
        }
    }
    if (best_in < 3)
        return 0.0f;
    /* Refine on the sample's close inliers (a third of the band: a face
     * standing on the plane must not tilt it). */
    int k = 0;
    for (int i = 0; i < m; i++)
        if (fabsf(plane_dist(best, cf->sample[i])) <= p->plane_dist_m / 3.0f)
            memcpy(cf->sample[k++], cf->sample[i], sizeof cf->sample[0]);
    float refined[4];
    if (cloud_fit_plane((const float (*)[3])cf->sample, k, refined, NULL) == 0)
        memcpy(best, refined, sizeof refined);
    return (float)best_in / (float)m;
}

enum { F_NONE = 0, F_RAW = 1, F_REMOVED = 2, F_KEPT = 4 };

static int two_cloud_grow(cloud_filter *cf, const float (*raw)[3], int n_raw, const float (*ext)[3],
                          int n_ext, const uint8_t *object, const cloud_connected_params *p,
                          float plane[4], int *keep)
{
    float pl[4] = { 0, 0, 0, 0 };
    if (plane)
        memset(plane, 0, 4 * sizeof *plane);
    if (n_raw <= 0 || n_ext <= 0 || n_ext > cf->cap)
        return 0;
    float step = p->connect_m > 1e-4f ? p->connect_m : 1e-4f;
    if (voxel_index_build(cf->vi, ext, n_ext, step) != 0)
        return 0;
    memset(cf->flag, F_NONE, (size_t)n_ext);

    /* raw's points inside ext: the nearest ext point, when it is the
     * same position to a tenth of a millimetre. */
    int n_seed = 0;
    for (int i = 0; object && i < n_ext; i++)
        if (object[i] & 1) {
            cf->flag[i] |= F_RAW;
            n_seed++;
        }
    for (int i = 0; !object && i < n_raw; i++) {
        int j;
        float d2;
        if (voxel_index_knn(cf->vi, raw[i], 1, 1, &j, &d2) == 1 && d2 <= 1e-8f &&
            !(cf->flag[j] & F_RAW)) {
            cf->flag[j] |= F_RAW;
            n_seed++;
        }
    }
    if (n_seed == 0)
        return 0;

    double c[3], mu, sd;
    centroid(raw, n_raw, c);
    dist_stats(raw, n_raw, c, &mu, &sd);

    /* Supporting plane: the given one, or from the points outside the
     * segment. */
    float share;
    if (p->support) {
        memcpy(pl, p->support, sizeof pl);
        share = 1.0f;
    } else {
        share = ransac_plane(cf, ext, n_ext, p, c, pl);
    }
    int have_plane = share >= p->plane_min_frac;
    if (have_plane) {
        float toward = plane_dist(pl, p->view_m);
        if (toward < 0.0f)
            for (int a = 0; a < 4; a++)
                pl[a] = -pl[a];
        int raw_on = 0;
        for (int i = 0; i < n_ext; i++)
            if ((cf->flag[i] & F_RAW) && plane_dist(pl, ext[i]) <= p->plane_dist_m)
                raw_on++;
        int spare_raw = 2 * raw_on > n_seed;   /* a flat object: keep its points */
        for (int i = 0; i < n_ext; i++)
            if (plane_dist(pl, ext[i]) <= p->plane_dist_m &&
                !(spare_raw && (cf->flag[i] & F_RAW)) && !(object && (object[i] & 4)))
                cf->flag[i] |= F_REMOVED;
        if (plane)
            memcpy(plane, pl, sizeof pl);
    }

    /* Growth limit around raw's centroid. */
    double limit = p->radius_sigma_k > 0.0f ? mu + p->radius_sigma_k * sd : INFINITY;

    int head = 0, tail = 0;
    for (int i = 0; i < n_ext; i++)
        if ((cf->flag[i] & (F_RAW | F_REMOVED)) == F_RAW && dist_to(ext[i], c) <= limit) {
            cf->flag[i] |= F_KEPT;
            cf->queue[tail++] = i;
        }
    while (head < tail) {
        int i = cf->queue[head++];
        int cnt = voxel_index_radius(cf->vi, ext[i], step, cf->nbr, NBR_MAX);
        if (cnt > NBR_MAX)
            cnt = NBR_MAX;
        for (int t = 0; t < cnt; t++) {
            int j = cf->nbr[t];
            if (cf->flag[j] & (F_KEPT | F_REMOVED) || (object && !object[j]))
                continue;
            if (dist_to(ext[j], c) > limit)
                continue;
            cf->flag[j] |= F_KEPT;
            cf->queue[tail++] = j;
        }
    }
    int m = 0;
    for (int i = 0; i < n_ext; i++)
        if (cf->flag[i] & F_KEPT)
            keep[m++] = i;
    return m;
}

int cloud_two_cloud_connected(cloud_filter *cf, const float (*raw)[3], int n_raw,
                              const float (*ext)[3], int n_ext,
                              const cloud_connected_params *p, float plane[4], int *keep)
{
    return two_cloud_grow(cf, raw, n_raw, ext, n_ext, NULL, p, plane, keep);
}

int cloud_two_cloud_object(cloud_filter *cf, const float (*raw)[3], int n_raw,
                           const float (*ext)[3], int n_ext, const uint8_t *object,
                           const cloud_connected_params *p, float plane[4], int *keep)
{
    return two_cloud_grow(cf, raw, n_raw, ext, n_ext, object, p, plane, keep);
}

int cloud_sor(cloud_filter *cf, const float (*pts)[3], int n, int k, float n_sigma,
              float cell_m, int *keep)
{
    if (n <= 0)
        return 0;
    if (k < 1)
        k = 1;
    if (k > SOR_K_MAX - 1)
        k = SOR_K_MAX - 1;
    if (n > cf->cap || voxel_index_build(cf->vi, pts, n, cell_m) != 0)
        return 0;
    int idx[SOR_K_MAX];
    float d2[SOR_K_MAX];
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < n; i++) {
        int m = voxel_index_knn(cf->vi, pts[i], k + 1, 4, idx, d2);
        double sum = 0.0;
        for (int j = 1; j < m; j++)   /* the first is the point itself */
            sum += sqrt(d2[j]);
        /* A point with no neighbour within the search counts as far. */
        double d = m > 1 ? sum / (m - 1) : 4.0 * cell_m;
        if (m > 1 && m < k + 1)
            d = (sum + (k + 1 - m) * 4.0 * cell_m) / k;
        cf->val[i] = (float)d;
        s += d;
        s2 += d * d;
    }
    double mu = s / n, var = s2 / n - mu * mu, sd = var > 0.0 ? sqrt(var) : 0.0;
    double thr = mu + n_sigma * sd;
    int m = 0;
    for (int i = 0; i < n; i++)
        if (cf->val[i] <= thr)
            keep[m++] = i;
    return m;
}

int cloud_uniform(cloud_filter *cf, const float (*pts)[3], int n, float d_min_m, int *keep)
{
    if (n <= 0)
        return 0;
    if (!(d_min_m > 0.0f) || n > cf->cap) {
        for (int i = 0; i < n; i++)
            keep[i] = i;
        return n;
    }
    if (voxel_index_build(cf->vi, pts, n, d_min_m) != 0)
        return 0;
    memset(cf->flag, 0, (size_t)n);
    int m = 0;
    float r = nextafterf(d_min_m, 0.0f);   /* strictly closer than d_min */
    for (int i = 0; i < n; i++) {
        int cnt = voxel_index_radius(cf->vi, pts[i], r, cf->nbr, NBR_MAX);
        if (cnt > NBR_MAX)
            cnt = NBR_MAX;
        int near_kept = 0;
        for (int t = 0; t < cnt && !near_kept; t++)
            near_kept = cf->flag[cf->nbr[t]];
        if (!near_kept) {
            cf->flag[i] = 1;
            keep[m++] = i;
        }
    }
    return m;
}
